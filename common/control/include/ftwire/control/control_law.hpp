#pragma once
/// @file The control law δb_i = K·J_η(ã_i)·(a_t − ã_i), b_{i+1} = b_i·exp(δb_i) (thesis §4.1.3).
///
/// J_η(ã) is the forward model's Jacobian at the measured wire state (δb ≈ J δa, δb the body
/// twist of the second gripper, rotation first). To first order the wire state then moves by
/// J⁻¹δb = K(a_t − ã): the error in A shrinks by (1 − K) per step on the exact model, whatever
/// the conditioning of J, as long as the per-step limits do not bind.
#include <string>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

struct Step {
  bool ok = false;
  std::string error;                   ///< one line when !ok (forward model failure, bad input)
  Vec6 raw_twist = Vec6::Zero();       ///< K·J·(a_t − ã) before limits, (rad, m), body frame of b_i
  Vec6 twist = Vec6::Zero();           ///< after limits: δb_i = scale · raw_twist
  double scale = 1.0;                  ///< limit scale s ∈ (0, 1]
  Mat6 jacobian = Mat6::Zero();        ///< J_η(ã), (rad, m) per (N·m, N)
  Pose model_pose = Pose::Identity();  ///< Γ_η(ã): the model's b for the measured state
  Vec6 measured_a = Vec6::Zero();      ///< ã (N·m, N, base wire frame): the state the step starts from
  Vec6 predicted_a = Vec6::Zero();     ///< ã + s·K·(a_t − ã) (N·m, N): linear prediction of a_{i+1}
};

/// One controller step from the averaged measured state a_meas towards a_target (both SI, base
/// wire frame), with model parameters p and the model's weight `load` (forward_model.hpp; the
/// default is the weightless rod). Does not apply b_i (see next_pose()).
Step compute_step(const rod::WireParams& p, const Vec6& a_meas, const Vec6& a_target, double gain,
                  const StepLimits& limits, const Loading& load = {});

/// The same step cut to `factor` ∈ [0, 1] of itself: twist, scale and the linear prediction
/// (ã + s·K·(a_t − ã), linear in s) scaled together, so the safety check judges the step sent.
Step shortened(Step step, double factor);

/// b_{i+1} = b_i · exp(δb): the commanded pose of the second gripper (base wire frame).
Pose next_pose(const Pose& b, const Vec6& twist);

}  // namespace ftwire::control
