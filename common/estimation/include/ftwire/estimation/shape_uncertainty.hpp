#pragma once
/// @file Per-point uncertainty of an estimated shape: the covariance Σ_a of the wire state the
/// shape was computed from (N·m, N; base wire frame: the sensor noise of one sample, of the
/// averaged wrench, or the fusion's posterior) propagated to each centreline point through its
/// Jacobian J_k = ∂p_k/∂a (rod::ForwardResult::point_jacobians):
///
///   Σ_k = J_k Σ_a J_kᵀ (m²),   σ_k = √trace Σ_k (m),
///
/// so σ_k is the RMS distance of the estimated point from its mean over repeated noisy wire
/// states, to first order. Published per point in WireShape.point_std, so a planner knows where
/// the shape is unsure (near the base it is sure: p_0 is fixed, J_0 = 0).
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::estimation {

using PointJacobian = Eigen::Matrix<double, 3, 6>;

/// σ_k for every point; empty when `cov` is not a finite symmetric positive semi-definite 6×6
/// matrix (tolerance 1e-12 relative) or a Jacobian is not finite. Never throws.
std::vector<double> point_std(const std::vector<PointJacobian>& jacobians, const geometry::Mat6& cov);

/// Σ_a = diag(σ²) of independent per-channel standard deviations (N·m ×3, N ×3).
geometry::Mat6 diagonal_covariance(const geometry::Vec6& std_dev);

}  // namespace ftwire::estimation
