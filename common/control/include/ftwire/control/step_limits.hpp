#pragma once
/// @file Per-step limits on a gripper twist δb = (ω, v), rotation first (rad, m).
#include "ftwire/control/config.hpp"

namespace ftwire::control {

/// Largest s ∈ (0, 1] with ‖s·ω‖ ≤ max_rotation and ‖s·v‖ ≤ max_translation. 1 when the twist is
/// within both limits (or zero). Non-positive or non-finite limits give 0.
double limit_scale(const Vec6& twist, const StepLimits& limits);

/// limit_scale(twist, limits) · twist: the same direction, within both limits.
Vec6 limit_twist(const Vec6& twist, const StepLimits& limits);

}  // namespace ftwire::control
