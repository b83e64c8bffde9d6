#pragma once
/// @file Open-loop baseline: the gripper poses of a sequence of wire states predicted once by
/// the forward model, executed without feedback.
#include <string>
#include <vector>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

/// n ≥ 2 states on the straight line from a0 to a1 in A (both ends included), N·m and N.
std::vector<Vec6> straight_line(const Vec6& a0, const Vec6& a1, int n);

struct OpenLoopPlan {
  bool ok = false;
  std::string error;         ///< one line: which state failed (model failure, unstable, singular)
  std::vector<Pose> poses;   ///< commanded b_k, base wire frame; poses[0] is the start pose
  std::vector<Vec6> states;  ///< the wire states a_k they were predicted for
};

/// Predicted poses for `states` (model p), anchored at the current pose b0 and wire state a0:
/// b_k = b0·Γ(a0)⁻¹·Γ(a_k), the model's motion relative to where the gripper is (no jump at the
/// start when the model's Γ(a0) is off). On the exact model b0 = Γ(a0), so b_k = Γ(a_k). With
/// check_stability, an unstable or singular state fails the plan (nothing is executed). Γ is
/// the model with weight `load` (forward_model.hpp; default weightless).
OpenLoopPlan plan_open_loop(const rod::WireParams& p, const Pose& b0, const Vec6& a0,
                            const std::vector<Vec6>& states, bool check_stability, const Loading& load = {});

}  // namespace ftwire::control
