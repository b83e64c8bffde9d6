#include "ftwire/estimation/shape_uncertainty.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace ftwire::estimation {

std::vector<double> point_std(const std::vector<PointJacobian>& jacobians, const geometry::Mat6& cov) {
  if (!cov.allFinite()) return {};
  const double scale = cov.cwiseAbs().maxCoeff();
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return {};
  const Eigen::SelfAdjointEigenSolver<geometry::Mat6> eig(cov, Eigen::EigenvaluesOnly);
  if (eig.eigenvalues().minCoeff() < -1e-12 * scale) return {};
  std::vector<double> out;
  out.reserve(jacobians.size());
  for (const auto& J : jacobians) {
    if (!J.allFinite()) return {};
    const double var = (J * cov * J.transpose()).trace();
    out.push_back(std::sqrt(std::max(0.0, var)));
  }
  return out;
}

geometry::Mat6 diagonal_covariance(const geometry::Vec6& std_dev) {
  return std_dev.cwiseProduct(std_dev).asDiagonal();
}

}  // namespace ftwire::estimation
