#pragma once
/// @file Per-step limits on a gripper twist δb = (ω, v), rotation first (rad, m).
#include "ftwire/control/config.hpp"

namespace ftwire::control {

/// Largest s ∈ (0, 1] with ‖s·ω‖ ≤ max_rotation and ‖s·v‖ ≤ max_translation. 1 when the twist is
/// within both limits (or zero). Non-positive or non-finite limits give 0.
double limit_scale(const Vec6& twist, const StepLimits& limits);

/// limit_scale(twist, limits) · twist: the same direction, within both limits.
Vec6 limit_twist(const Vec6& twist, const StepLimits& limits);

/// Reach of the second gripper: the largest s ∈ [0, 1] with ‖translation(b·exp(s·twist))‖ ≤
/// max(reach_m, ‖translation(b)‖) (m, base wire frame, b the pose the step starts from). An
/// inextensible wire of length L cannot hold its ends farther apart than L, and near L it is
/// taut, so the controller shortens a step (direction kept) instead of commanding a pose the wire
/// does not allow; a start already beyond reach_m may move inwards but not farther out. 1 when
/// the whole step stays within; bisection to 1e-9 of the step otherwise (the returned s is
/// within, s + 1e-9 is not, at the first crossing found). Non-finite input or reach_m ≤ 0 → 0.
double reach_scale(const Pose& b, const Vec6& twist, double reach_m);

}  // namespace ftwire::control
