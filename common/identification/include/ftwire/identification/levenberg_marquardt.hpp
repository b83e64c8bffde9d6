#pragma once
/// @file Box-constrained Levenberg–Marquardt with finite-difference Jacobians.
///
/// Used to refine the best particle: θ is 3- or 4-dimensional, so a forward-difference Jacobian
/// costs only d extra residual evaluations. Marquardt scaling (λ·diag(JᵀJ)); trial points are
/// projected onto the box.
#include <Eigen/Core>
#include <functional>
#include <string>

namespace ftwire::identification {

struct LmOptions {
  int max_iterations = 15;
  double initial_lambda = 1e-3;
  double step_tolerance = 1e-7;       ///< stop when ‖Δθ‖∞ < this (θ is log η: relative 1e-7)
  double cost_tolerance = 1e-10;      ///< stop when the relative cost decrease < this
  double gradient_tolerance = 1e-12;  ///< stop when ‖Jᵀr‖∞ < this · max(1, ‖r‖²)
  double fd_step = 1e-6;              ///< forward-difference step in θ
  /// Estimator only: LM is run from the best `starts` mutually distinct personal bests of the
  /// swarm (≥ 0.05 apart in the unit cube) and the lowest cost wins. In 4-D a few local starts
  /// are much cheaper than more swarm iterations at escaping the local minima of the cost.
  int starts = 3;
  /// Estimator only, whitened (noise-weighted) absolute cost: if the best fit's cost exceeds
  /// escalation_chi2 × its residual count (a fit far worse than the noise explains), LM is also
  /// run from every other distinct personal best. 0 disables.
  double escalation_chi2 = 25.0;
};

/// Residual function: fills r for θ; returns false if it cannot be evaluated.
using ResidualFunction = std::function<bool(const Eigen::VectorXd& theta, Eigen::VectorXd& r)>;

struct LmResult {
  bool ok = false;           ///< false: the residuals could not be evaluated at the start
  bool converged = false;    ///< stopped by a tolerance (not by max_iterations or λ overflow)
  std::string reason;        ///< which criterion stopped it
  Eigen::VectorXd theta;     ///< optimum
  Eigen::VectorXd r;         ///< residuals at theta
  Eigen::MatrixXd jacobian;  ///< ∂r/∂θ at theta (finite differences)
  double cost = 0.0;         ///< ‖r‖² at theta
  int iterations = 0;
  int evaluations = 0;  ///< residual evaluations, including the Jacobians'
};

/// Minimises ‖r(θ)‖² from theta0 within [lower, upper].
LmResult levenberg_marquardt(const ResidualFunction& f, const Eigen::VectorXd& theta0,
                             const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const LmOptions& opt = {});

/// Forward-difference Jacobian of f at theta (backward on the upper bound or where the forward
/// point fails). Returns false if neither side can be evaluated for some column.
bool finite_difference_jacobian(const ResidualFunction& f, const Eigen::VectorXd& theta,
                                const Eigen::VectorXd& r0, const Eigen::VectorXd& upper, double step,
                                Eigen::MatrixXd& J, int* evaluations = nullptr);

}  // namespace ftwire::identification
