#include "ftwire/sensing/shape_calibration_fit.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ftwire::sensing {
namespace {

/// Features φ(w) = (w, [m(w)], 1).
Eigen::VectorXd features(const Vec6& w, bool quadratic) {
  Eigen::VectorXd f(quadratic ? 28 : 7);
  f.head<6>() = w;
  if (quadratic) f.segment<21>(6) = quadratic_monomials(w);
  f(f.size() - 1) = 1.0;
  return f;
}

struct Evaluation {
  bool ok = false;
  std::string error;
  double cost = 0.0;
  double sum2 = 0.0;  ///< Σ‖r‖² over used samples, m²
  std::size_t markers = 0;
  std::vector<double> sample_rms;
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
};

class Problem {
 public:
  Problem(const std::vector<ShapeCalibrationSample>& samples, bool quadratic, const Eigen::VectorXd& phi0,
          const ShapeResidualFn& model, const ShapeCalibrationOptions& o)
      : samples_(samples), quadratic_(quadratic), model_(model), o_(o) {
    F_ = quadratic ? 28 : 7;
    P_ = phi0.size();
    // Feature scale D: RMS of each feature over the samples (the offset's feature is 1).
    D_ = Eigen::VectorXd::Zero(F_);
    for (const auto& s : samples_) D_ += features(s.raw, quadratic_).cwiseAbs2();
    D_ = (D_ / static_cast<double>(std::max<std::size_t>(1, samples_.size()))).cwiseSqrt();
    for (Eigen::Index j = 0; j < F_; ++j)
      if (!(D_(j) > 0.0) || !std::isfinite(D_(j))) D_(j) = 1.0;
  }

  [[nodiscard]] Eigen::Index unknowns() const { return 6 * F_ + P_; }
  [[nodiscard]] Eigen::Index coefficients() const { return 6 * F_; }

  /// x = (θ̃ row-major over B̃ (6 × F), φ) from the calibration coefficients [G Q o].
  [[nodiscard]] Eigen::VectorXd pack(const Eigen::MatrixXd& coeffs, const Eigen::VectorXd& phi) const {
    Eigen::VectorXd x(unknowns());
    for (Eigen::Index i = 0; i < 6; ++i)
      for (Eigen::Index j = 0; j < F_; ++j) x(i * F_ + j) = coeffs(i, j) * D_(j) / o_.wrench_scale(i);
    x.tail(P_) = phi;
    return x;
  }
  /// [G Q o] (6 × F) from x.
  [[nodiscard]] Eigen::MatrixXd coefficients_of(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd c(6, F_);
    for (Eigen::Index i = 0; i < 6; ++i)
      for (Eigen::Index j = 0; j < F_; ++j) c(i, j) = x(i * F_ + j) * o_.wrench_scale(i) / D_(j);
    return c;
  }

  /// Marks the samples the model evaluates at x; returns how many.
  std::size_t select(const Eigen::VectorXd& x) {
    used_.assign(samples_.size(), false);
    std::size_t n = 0;
    const Eigen::MatrixXd c = coefficients_of(x);
    const Eigen::VectorXd phi = x.tail(P_);
    marker_total_ = 0;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const auto& s = samples_[k];
      if (!s.raw.allFinite() || s.markers.empty()) continue;
      const Vec6 a = c * features(s.raw, quadratic_);
      if (!a.allFinite()) continue;
      const ShapeResidual r = model_(a, phi, s.markers, false);
      if (!r.ok || !r.r.allFinite()) continue;
      used_[k] = true;
      marker_total_ += s.markers.size();
      ++n;
    }
    n_used_ = n;
    return n;
  }

  Evaluation evaluate(const Eigen::VectorXd& x, const Eigen::VectorXd& x0, bool jacobians) const {
    Evaluation e;
    const Eigen::Index U = unknowns();
    if (jacobians) {
      e.H = Eigen::MatrixXd::Zero(U, U);
      e.g = Eigen::VectorXd::Zero(U);
    }
    e.sample_rms.assign(samples_.size(), std::numeric_limits<double>::quiet_NaN());
    const double mean_markers = static_cast<double>(marker_total_) / static_cast<double>(n_used_);
    const double Z = static_cast<double>(n_used_) * mean_markers * o_.marker_scale_m * o_.marker_scale_m;
    const Eigen::MatrixXd c = coefficients_of(x);
    const Eigen::VectorXd phi = x.tail(P_);
    Eigen::MatrixXd J;
    double loss = 0.0;
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      if (!used_[k]) continue;
      const auto& s = samples_[k];
      const Eigen::VectorXd f = features(s.raw, quadratic_);
      const Vec6 a = c * f;
      const ShapeResidual r = a.allFinite() ? model_(a, phi, s.markers, jacobians) : ShapeResidual{};
      if (!r.ok || !r.r.allFinite()) {
        e.error = "the model failed on a sample: " + (r.error.empty() ? std::string("not finite") : r.error);
        return e;
      }
      const auto K = static_cast<double>(s.markers.size());
      const double s2 = r.r.squaredNorm();
      const double rms = std::sqrt(s2 / K);
      e.sample_rms[k] = rms;
      e.sum2 += s2;
      e.markers += s.markers.size();
      double w = 1.0;
      if (o_.huber_m > 0.0 && rms > o_.huber_m) {
        loss += K * (2.0 * o_.huber_m * rms - o_.huber_m * o_.huber_m);
        w = o_.huber_m / rms;
      } else {
        loss += s2;
      }
      if (!jacobians) continue;
      const Eigen::Index rows = r.r.size();
      if (r.dr_da.rows() != rows || r.dr_da.cols() != 6 ||
          r.dr_dphi.rows() != (P_ > 0 ? rows : r.dr_dphi.rows()) || r.dr_dphi.cols() != P_) {
        e.error = "the model returned Jacobians of the wrong size";
        return e;
      }
      J.resize(rows, U);
      const Eigen::VectorXd fs = f.cwiseQuotient(D_);
      for (Eigen::Index i = 0; i < 6; ++i) {
        const Eigen::VectorXd col = r.dr_da.col(i) * o_.wrench_scale(i);
        for (Eigen::Index j = 0; j < F_; ++j) J.col(i * F_ + j) = col * fs(j);
      }
      if (P_ > 0) J.rightCols(P_) = r.dr_dphi;
      if (!J.allFinite()) {
        e.error = "the model returned a non-finite Jacobian";
        return e;
      }
      e.H.selfadjointView<Eigen::Lower>().rankUpdate(J.transpose(), w / Z);
      e.g.noalias() += (w / Z) * (J.transpose() * r.r);
    }
    const Eigen::VectorXd d = (x - x0).head(coefficients());
    e.cost = loss / Z + o_.prior_weight * d.squaredNorm();
    if (jacobians) {
      e.H = e.H.selfadjointView<Eigen::Lower>();
      e.H.diagonal().head(coefficients()).array() += o_.prior_weight;
      e.g.head(coefficients()) += o_.prior_weight * d;
    }
    e.ok = std::isfinite(e.cost);
    if (!e.ok) e.error = "cost is not finite";
    return e;
  }

 private:
  const std::vector<ShapeCalibrationSample>& samples_;
  bool quadratic_;
  const ShapeResidualFn& model_;
  const ShapeCalibrationOptions& o_;
  Eigen::Index F_ = 7;
  Eigen::Index P_ = 0;
  Eigen::VectorXd D_;
  std::vector<bool> used_;
  std::size_t n_used_ = 0;
  std::size_t marker_total_ = 0;
};

ShapeCalibrationResult fit(const std::vector<ShapeCalibrationSample>& samples, bool quadratic,
                           const Eigen::MatrixXd& start, const Eigen::VectorXd& phi0,
                           const ShapeResidualFn& model, const ShapeCalibrationOptions& o) {
  ShapeCalibrationResult res;
  res.quadratic = quadratic;
  if (!model) {
    res.error = "shape calibration: no model";
    return res;
  }
  if (!o.wrench_scale.allFinite() || !(o.wrench_scale.minCoeff() > 0.0) || !(o.marker_scale_m > 0.0) ||
      !(o.prior_weight >= 0.0) || !(o.huber_m >= 0.0) || o.max_iterations < 0 || !phi0.allFinite() ||
      !start.allFinite()) {
    res.error =
        "shape calibration: options: wrench_scale and marker_scale_m must be > 0, prior_weight and huber_m "
        ">= 0, "
        "start and phi0 finite";
    return res;
  }
  Problem pb(samples, quadratic, phi0, model, o);
  const Eigen::VectorXd x0 = pb.pack(start, phi0);
  res.used = pb.select(x0);
  const std::size_t min_samples = quadratic ? 28 : 7;
  if (res.used < min_samples) {
    res.error = "shape calibration: the model evaluates " + std::to_string(res.used) + " of " +
                std::to_string(samples.size()) + " samples at the start, need at least " +
                std::to_string(min_samples);
    return res;
  }
  Eigen::VectorXd x = x0;
  Evaluation cur = pb.evaluate(x, x0, true);
  if (!cur.ok) {
    res.error = "shape calibration: " + cur.error;
    return res;
  }
  res.initial_cost = cur.cost;
  res.initial_rms_m = std::sqrt(cur.sum2 / static_cast<double>(cur.markers));
  double mu = 1e-4;
  int it = 0;
  for (; it < o.max_iterations; ++it) {
    bool accepted = false;
    bool converged = false;
    for (int tries = 0; tries < 10 && !accepted; ++tries) {
      Eigen::MatrixXd A = cur.H;
      // Marquardt's scaling: damp each unknown by its own curvature (floor for unexcited ones).
      const double floor = 1e-12 * std::max(1e-300, cur.H.diagonal().maxCoeff());
      for (Eigen::Index i = 0; i < A.rows(); ++i) A(i, i) += mu * std::max(cur.H(i, i), floor) + floor;
      const Eigen::VectorXd dx = A.ldlt().solve(-cur.g);
      if (!dx.allFinite()) {
        mu *= 10.0;
        continue;
      }
      const Eigen::VectorXd xt = x + dx;
      Evaluation trial = pb.evaluate(xt, x0, true);
      if (trial.ok && trial.cost < cur.cost) {
        converged = cur.cost - trial.cost < o.relative_tolerance * cur.cost;
        x = xt;
        cur = std::move(trial);
        mu = std::max(mu * 0.3, 1e-9);
        accepted = true;
      } else {
        mu *= 10.0;
      }
    }
    if (o.progress) o.progress(it + 1, cur.cost, std::sqrt(cur.sum2 / static_cast<double>(cur.markers)));
    if (!accepted || converged) {
      ++it;
      break;
    }
  }
  res.iterations = it;
  res.cost = cur.cost;
  res.rms_m = std::sqrt(cur.sum2 / static_cast<double>(cur.markers));
  res.sample_rms_m = cur.sample_rms;
  res.phi = x.tail(phi0.size());
  const Eigen::MatrixXd c = pb.coefficients_of(x);
  const Mat6 G = c.leftCols<6>();
  const Vec6 off = c.col(c.cols() - 1);
  if (quadratic) {
    res.quadratic_calibration = QuadraticCalibration(G, c.middleCols<21>(6), off);
    res.quadratic_calibration.samples = res.used;
  } else {
    res.linear = LinearCalibration(G, off);
    res.linear.samples = res.used;
  }
  res.ok = x.allFinite();
  if (!res.ok) res.error = "shape calibration: not finite";
  return res;
}

}  // namespace

ShapeCalibrationResult fit_shape_calibration(const std::vector<ShapeCalibrationSample>& samples,
                                             const LinearCalibration& start, const Eigen::VectorXd& phi0,
                                             const ShapeResidualFn& model,
                                             const ShapeCalibrationOptions& options) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, options.quadratic ? 28 : 7);
  c.leftCols<6>() = start.gain();
  c.col(c.cols() - 1) = start.offset();
  return fit(samples, options.quadratic, c, phi0, model, options);
}

ShapeCalibrationResult fit_shape_calibration(const std::vector<ShapeCalibrationSample>& samples,
                                             const QuadraticCalibration& start, const Eigen::VectorXd& phi0,
                                             const ShapeResidualFn& model,
                                             const ShapeCalibrationOptions& options) {
  Eigen::MatrixXd c(6, 28);
  c.leftCols<6>() = start.gain();
  c.middleCols<21>(6) = start.quadratic();
  c.col(27) = start.offset();
  return fit(samples, true, c, phi0, model, options);
}

}  // namespace ftwire::sensing
