#include "ftwire/sensing/calibration_fit.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

namespace ftwire::sensing {

CalibrationFitResult fit_linear_calibration(const std::vector<CalibrationPair>& pairs,
                                            const CalibrationFitOptions& options) {
  CalibrationFitResult r;
  const std::size_t n = pairs.size();
  r.samples = n;
  constexpr std::size_t kUnknowns = 7;  // per output axis: 6 gains + 1 offset
  if (n < kUnknowns) {
    r.error = "calibration fit: " + std::to_string(n) + " pairs, need at least " + std::to_string(kUnknowns) +
              " (6 gains + 1 offset per axis)";
    return r;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!pairs[k].raw.allFinite() || !pairs[k].model.allFinite()) {
      r.error = "calibration fit: pair " + std::to_string(k) + " has a non-finite value";
      return r;
    }
  }
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd X(rows, 7);
  Eigen::MatrixXd Y(rows, 6);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const auto& p = pairs[static_cast<std::size_t>(k)];
    X.block<1, 6>(k, 0) = p.raw.transpose();
    X(k, 6) = 1.0;
    Y.row(k) = p.model.transpose();
  }
  // Column scaling: torques (~0.1 N·m) and forces (~1 N) share one rank test.
  Eigen::VectorXd scale(7);
  for (Eigen::Index c = 0; c < 7; ++c) {
    const double s = X.col(c).norm() / std::sqrt(static_cast<double>(n));
    scale(c) = s > 0.0 ? s : 1.0;
  }
  const Eigen::MatrixXd Xs = X * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Xs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  r.condition = sv(6) > 0.0 ? sv(0) / sv(6) : std::numeric_limits<double>::infinity();
  if (!(sv(6) > options.rank_tolerance * sv(0))) {
    // Name the least-excited direction to help the operator.
    const Eigen::VectorXd v = svd.matrixV().col(6);
    Eigen::Index worst = 0;
    v.cwiseAbs().maxCoeff(&worst);
    static const char* kNames[] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z", "offset"};
    std::ostringstream os;
    os << "calibration fit: data are rank deficient (condition " << r.condition
       << "): the raw wrenches do not excite all axes independently (weakest direction mostly "
       << kNames[worst] << ")";
    r.error = os.str();
    return r;
  }
  const Eigen::MatrixXd B = scale.cwiseInverse().asDiagonal() * svd.solve(Y);  // 7×6
  const Mat6 G = B.topRows<6>().transpose();
  const Vec6 o = B.row(6).transpose();
  const Eigen::MatrixXd res = Y - X * B;
  Eigen::MatrixXd raw_res(rows, 6);
  for (Eigen::Index k = 0; k < rows; ++k) raw_res.row(k) = Y.row(k) - X.block<1, 6>(k, 0);
  for (Eigen::Index i = 0; i < 6; ++i) {
    r.residual_rms(i) = std::sqrt(res.col(i).squaredNorm() / static_cast<double>(n));
    r.uncalibrated_rms(i) = std::sqrt(raw_res.col(i).squaredNorm() / static_cast<double>(n));
  }
  r.calibration = LinearCalibration(G, o);
  r.calibration.residual_rms = r.residual_rms;
  r.calibration.samples = n;
  r.ok = true;
  return r;
}

}  // namespace ftwire::sensing
