#pragma once
/// @file Absolute cost: Σ‖log(Γ_η(ã_i)⁻¹ b̃_i)‖², predicted against measured tip pose.
#include <Eigen/Core>
#include <span>

#include "ftwire/identification/cost.hpp"

namespace ftwire::identification {

/// Fills r (size 6·n) with the weighted residuals (ω, v/ℓ) of log(Γ_η(ã_i)⁻¹ b̃_i), the body
/// twist from the predicted to the measured second-gripper pose, sample i in rows 6i..6i+5.
/// Returns false (r unspecified) if the rod model fails for any sample.
/// Requires opt.length_scale_m > 0.
bool absolute_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                        Eigen::VectorXd& r);

}  // namespace ftwire::identification
