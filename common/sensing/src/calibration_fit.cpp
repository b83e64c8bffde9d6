#include "ftwire/sensing/calibration_fit.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>

namespace ftwire::sensing {
namespace {

/// The least-squares core shared by both fits: B (features + 1) × 6 and the statistics.
struct Core {
  bool ok = false;
  std::string error;
  Eigen::MatrixXd B;
  Vec6 residual_rms = Vec6::Zero();
  Vec6 uncalibrated_rms = Vec6::Zero();
  double condition = 0.0;
};

const char* feature_name(Eigen::Index c, Eigen::Index features) {
  static const char* kAxes[] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z"};
  if (c == features) return "offset";
  if (c < 6) return kAxes[c];
  return "a product term";
}

template <class Features>
Core solve(const std::vector<CalibrationPair>& pairs, Eigen::Index features, const Features& feature_row,
           const char* unknowns_text, const CalibrationFitOptions& options) {
  Core r;
  const std::size_t n = pairs.size();
  const Eigen::Index unknowns = features + 1;
  if (n < static_cast<std::size_t>(unknowns)) {
    r.error = "calibration fit: " + std::to_string(n) + " pairs, need at least " + std::to_string(unknowns) +
              " (" + unknowns_text + " per axis)";
    return r;
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!pairs[k].raw.allFinite() || !pairs[k].model.allFinite()) {
      r.error = "calibration fit: pair " + std::to_string(k) + " has a non-finite value";
      return r;
    }
  }
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd X(rows, unknowns);
  Eigen::MatrixXd Y(rows, 6);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const auto& p = pairs[static_cast<std::size_t>(k)];
    X.row(k).head(features) = feature_row(p.raw).transpose();
    X(k, features) = 1.0;
    Y.row(k) = p.model.transpose();
  }
  // Column scaling: torques (~0.1 N·m), forces (~1 N) and their products share one rank test.
  Eigen::VectorXd scale(unknowns);
  for (Eigen::Index c = 0; c < unknowns; ++c) {
    const double s = X.col(c).norm() / std::sqrt(static_cast<double>(n));
    scale(c) = s > 0.0 ? s : 1.0;
  }
  const Eigen::MatrixXd Xs = X * scale.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Xs, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  const Eigen::Index last = unknowns - 1;
  r.condition = sv(last) > 0.0 ? sv(0) / sv(last) : std::numeric_limits<double>::infinity();
  if (!(sv(last) > options.rank_tolerance * sv(0))) {
    // Name the least-excited direction to help the operator.
    const Eigen::VectorXd v = svd.matrixV().col(last);
    Eigen::Index worst = 0;
    v.cwiseAbs().maxCoeff(&worst);
    std::ostringstream os;
    os << "calibration fit: data are rank deficient (condition " << r.condition
       << "): the raw wrenches do not excite all axes independently (weakest direction mostly "
       << feature_name(worst, features) << ")";
    r.error = os.str();
    return r;
  }
  r.B = scale.cwiseInverse().asDiagonal() * svd.solve(Y);
  const Eigen::MatrixXd res = Y - X * r.B;
  for (Eigen::Index i = 0; i < 6; ++i) {
    double raw2 = 0.0;
    for (Eigen::Index k = 0; k < rows; ++k) {
      const double d = Y(k, i) - pairs[static_cast<std::size_t>(k)].raw(i);
      raw2 += d * d;
    }
    r.residual_rms(i) = std::sqrt(res.col(i).squaredNorm() / static_cast<double>(n));
    r.uncalibrated_rms(i) = std::sqrt(raw2 / static_cast<double>(n));
  }
  r.ok = true;
  return r;
}

template <class Cal>
FitResult<Cal> result(const Core& core, std::size_t n) {
  FitResult<Cal> r;
  r.samples = n;
  r.error = core.error;
  r.condition = core.condition;
  r.residual_rms = core.residual_rms;
  r.uncalibrated_rms = core.uncalibrated_rms;
  r.ok = core.ok;
  return r;
}

}  // namespace

CalibrationFitResult fit_linear_calibration(const std::vector<CalibrationPair>& pairs,
                                            const CalibrationFitOptions& options) {
  const Core core = solve(
      pairs, 6, [](const Vec6& w) { return w; }, "6 gains + 1 offset", options);
  CalibrationFitResult r = result<LinearCalibration>(core, pairs.size());
  if (!r.ok) return r;
  r.calibration = LinearCalibration(core.B.topRows<6>().transpose(), core.B.row(6).transpose());
  r.calibration.residual_rms = r.residual_rms;
  r.calibration.samples = r.samples;
  return r;
}

QuadraticFitResult fit_quadratic_calibration(const std::vector<CalibrationPair>& pairs,
                                             const CalibrationFitOptions& options) {
  const Core core = solve(
      pairs, 27,
      [](const Vec6& w) {
        Eigen::Matrix<double, 27, 1> f;
        f << w, quadratic_monomials(w);
        return f;
      },
      "6 gains + 21 quadratic terms + 1 offset", options);
  QuadraticFitResult r = result<QuadraticCalibration>(core, pairs.size());
  if (!r.ok) return r;
  r.calibration = QuadraticCalibration(core.B.topRows<6>().transpose(), core.B.middleRows<21>(6).transpose(),
                                       core.B.row(27).transpose());
  r.calibration.residual_rms = r.residual_rms;
  r.calibration.samples = r.samples;
  return r;
}

CalibrationCrossValidation cross_validate_calibration(const std::vector<CalibrationPair>& pairs, int folds,
                                                      const CalibrationFitOptions& options) {
  CalibrationCrossValidation cv;
  cv.folds = folds;
  if (folds < 2) {
    cv.error = "cross-validation: folds must be >= 2";
    return cv;
  }
  Vec6 lin2 = Vec6::Zero();
  Vec6 quad2 = Vec6::Zero();
  std::size_t held = 0;
  for (int f = 0; f < folds; ++f) {
    std::vector<CalibrationPair> train;
    std::vector<CalibrationPair> test;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      (static_cast<int>(k % static_cast<std::size_t>(folds)) == f ? test : train).push_back(pairs[k]);
    const auto lin = fit_linear_calibration(train, options);
    const auto quad = fit_quadratic_calibration(train, options);
    if (!lin.ok || !quad.ok) {
      cv.error = "cross-validation fold " + std::to_string(f + 1) + "/" + std::to_string(folds) + ": " +
                 (lin.ok ? quad.error : lin.error);
      return cv;
    }
    for (const auto& p : test) {
      lin2 += (p.model - lin.calibration.apply(p.raw)).cwiseAbs2();
      quad2 += (p.model - quad.calibration.apply(p.raw)).cwiseAbs2();
    }
    held += test.size();
  }
  Vec6 mean = Vec6::Zero();
  for (const auto& p : pairs) mean += p.model;
  mean /= static_cast<double>(pairs.size());
  Vec6 spread2 = Vec6::Zero();
  for (const auto& p : pairs) spread2 += (p.model - mean).cwiseAbs2();
  spread2 /= static_cast<double>(pairs.size());
  const double n = static_cast<double>(held);
  cv.linear_rms = (lin2 / n).cwiseSqrt();
  cv.quadratic_rms = (quad2 / n).cwiseSqrt();
  for (int i = 0; i < 6; ++i) {
    const double s2 = spread2(i) > 0.0 ? spread2(i) : 1.0;
    cv.linear_score += lin2(i) / n / s2;
    cv.quadratic_score += quad2(i) / n / s2;
  }
  cv.ok = true;
  return cv;
}

}  // namespace ftwire::sensing
