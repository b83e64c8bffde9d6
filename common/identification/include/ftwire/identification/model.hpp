#pragma once
/// @file The forward model the costs evaluate: tip pose Γ_η(a) and Jacobian J_η(a), with or
/// without the wire's weight (gravity.hpp).
#include "ftwire/identification/cost.hpp"
#include "ftwire/identification/sample.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::identification {

/// Output of one model evaluation.
struct ModelPoint {
  Pose tip = Pose::Identity();   ///< Γ_η(a): second gripper's wire frame in the base wire frame (m)
  Mat6 jacobian = Mat6::Zero();  ///< J_η(a) = ∂(body twist of Γ)/∂a (rad, m per N·m, N); if requested
};

/// Evaluates the model at wire state `a` (N·m, N; base wire frame) for parameters `p`. Gravity
/// off (opt.gravity.enabled false): common/rod's Lie RK4 model (model_options()). Gravity on: the
/// loaded rod of common/sim with weight per length ρA·g, g = `gravity_base` if given (m/s², base
/// wire frame) else opt.gravity.gravity_base. Returns false if the model fails or gives
/// non-finite output.
bool evaluate_model(const rod::WireParams& p, const CostOptions& opt, const Vec6& a, bool jacobian,
                    const std::optional<Vec3>& gravity_base, ModelPoint& out);

}  // namespace ftwire::identification
