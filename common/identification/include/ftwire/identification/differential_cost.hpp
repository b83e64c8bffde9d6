#pragma once
/// @file Differential cost (thesis eq. 4.6): Σ‖J_η(ã*_i)·δã_i − δb̃_i‖² over consecutive pairs.
#include <Eigen/Core>
#include <span>

#include "ftwire/identification/cost.hpp"

namespace ftwire::identification {

/// Fills r (size 6·(n−1)) with the weighted residuals (ω, v/ℓ) of each consecutive pair,
/// pair i in rows 6i..6i+5, where J δã − δb̃ is the body twist error at the i-th second-gripper
/// pose. Returns false (r unspecified) if the rod model fails for any pair.
/// Requires opt.length_scale_m > 0.
bool differential_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                            Eigen::VectorXd& r);

}  // namespace ftwire::identification
