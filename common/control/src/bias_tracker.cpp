#include "ftwire/control/bias_tracker.hpp"

#include <Eigen/Cholesky>

namespace ftwire::control {

BiasTracker::BiasTracker(const Vec6& initial_std, const Vec6& drift_std)
    : initial_var_(initial_std.cwiseAbs2()),
      drift_var_(drift_std.cwiseAbs2()),
      cov_(initial_var_.asDiagonal()) {}

void BiasTracker::predict(std::int64_t t_ns) {
  if (t_ns_ && t_ns > *t_ns_) {
    const double dt = 1e-9 * static_cast<double>(t_ns - *t_ns_);
    cov_ += Mat6(Vec6(drift_var_ * dt).asDiagonal());
  }
  if (!t_ns_ || t_ns > *t_ns_) t_ns_ = t_ns;
}

bool BiasTracker::update(const Vec6& a_measured, const Mat6& a_measured_cov, const Vec6& a_fused,
                         const Mat6& a_fused_cov) {
  if (!a_measured.allFinite() || !a_fused.allFinite() || !a_measured_cov.allFinite() ||
      !a_fused_cov.allFinite())
    return false;
  const Eigen::LDLT<Mat6> s(cov_ + a_measured_cov);
  if (s.info() != Eigen::Success) return false;
  const Mat6 gain = s.solve(cov_).transpose();  // P·(P + Σ)⁻¹ (both symmetric)
  const Vec6 bias = bias_ + gain * (a_measured - bias_ - a_fused);
  Mat6 cov = cov_ - gain * cov_ + gain * a_fused_cov * gain.transpose();
  cov = 0.5 * (cov + cov.transpose());
  if (!bias.allFinite() || !cov.allFinite()) return false;
  bias_ = bias;
  cov_ = cov;
  return true;
}

void BiasTracker::reset() {
  bias_.setZero();
  cov_ = initial_var_.asDiagonal();
}

}  // namespace ftwire::control
