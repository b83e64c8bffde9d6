#include "ftwire/identification/uncertainty.hpp"

#include <Eigen/SVD>
#include <limits>

namespace ftwire::identification {

Uncertainty gauss_newton_uncertainty(const Eigen::MatrixXd& J, const Eigen::VectorXd& r,
                                     const Parameterisation& param, const Eigen::VectorXd& theta) {
  Uncertainty u;
  const int m = static_cast<int>(J.rows());
  const int d = static_cast<int>(J.cols());
  u.dof = m - d;
  u.condition = std::numeric_limits<double>::infinity();
  if (u.dof <= 0 || !J.allFinite()) return u;
  // Column-normalise so the condition number speaks about the data, not about units.
  Eigen::VectorXd scale = J.colwise().norm().transpose();
  if ((scale.array() <= 0.0).any()) return u;
  const Eigen::MatrixXd Jn = J * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jn, Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  if (s[d - 1] <= 0.0) return u;
  u.condition = s[0] / s[d - 1];
  u.residual_variance = r.squaredNorm() / u.dof;
  // (JᵀJ)⁻¹ = S⁻¹ V Σ⁻² Vᵀ S⁻¹ with S = diag(scale).
  const Eigen::MatrixXd V = svd.matrixV();
  const Eigen::MatrixXd inv_n = V * s.cwiseAbs2().cwiseInverse().asDiagonal() * V.transpose();
  const Eigen::MatrixXd cov_theta =
      u.residual_variance * scale.cwiseInverse().asDiagonal() * inv_n * scale.cwiseInverse().asDiagonal();
  const Eigen::MatrixXd D = param.eta_jacobian(theta);
  u.covariance = D * cov_theta * D.transpose();
  u.sigma = u.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  u.ok = true;
  return u;
}

}  // namespace ftwire::identification
