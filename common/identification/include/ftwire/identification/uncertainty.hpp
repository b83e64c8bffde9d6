#pragma once
/// @file Parameter uncertainty from the Gauss–Newton curvature of the cost at the optimum.
///
/// With r(θ) the residuals (m entries, d parameters) and J = ∂r/∂θ at the optimum θ*, the
/// Gauss–Newton curvature of ‖r‖² is 2JᵀJ. Treating the residuals as i.i.d. with variance
/// s² = ‖r‖²/(m − d) (the residual variance, estimated from the fit itself, so no noise model
/// is needed), Cov(θ) ≈ s²(JᵀJ)⁻¹. Because θ = log η, σ_η = η·σ_θ (delta method; for a round wire
/// c2 and c3 get the same σ). Valid for small, roughly Gaussian residuals; it under-reports when
/// the model itself is wrong (e.g. gravity ignored), where s² is dominated by bias.
#include <Eigen/Core>

#include "ftwire/identification/bounds.hpp"

namespace ftwire::identification {

struct Uncertainty {
  bool ok = false;                                       ///< false: m ≤ d or JᵀJ singular
  Eigen::Vector4d sigma = Eigen::Vector4d::Zero();       ///< σ of (c1, c2, c3, L): N·m², N·m², N·m², m
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Zero();  ///< Cov(η), same units squared
  double residual_variance = 0.0;                        ///< s², dimensionless (weighted residual units²)
  /// Condition number σ_max/σ_min of J with unit-norm columns (∞ if rank-deficient). Large means
  /// some combination of parameters is not determined by the data.
  double condition = 0.0;
  int dof = 0;  ///< m − d
};

/// Computes the uncertainty at θ from the residuals r and their Jacobian J (∂r/∂θ).
Uncertainty gauss_newton_uncertainty(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                     const Parameterisation& param, const Eigen::VectorXd& theta);

}  // namespace ftwire::identification
