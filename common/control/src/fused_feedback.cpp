#include "ftwire/control/fused_feedback.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/estimation/pose_wrench_fusion.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {

std::optional<std::string> FusionConfig::validate() const {
  if (!(pose_std_m > 0.0) || !std::isfinite(pose_std_m)) return "pose_std_m must be > 0 m";
  if (!(pose_std_rad > 0.0) || !std::isfinite(pose_std_rad)) return "pose_std_rad must be > 0 rad";
  if (!sample_std.allFinite() || (sample_std.array() <= 0.0).any()) return "sample_std must be 6 numbers > 0";
  if (!bias_std.allFinite() || (bias_std.array() < 0.0).any()) return "bias_std must be 6 numbers >= 0";
  if (!drift_std.allFinite() || (drift_std.array() < 0.0).any()) return "drift_std must be 6 numbers >= 0";
  return std::nullopt;
}

Feedback fused_feedback(const rod::WireParams& p, const Loading& load, const FusionConfig& config,
                        const Vec6& a_avg, const std::optional<Mat6>& a_cov, int samples, const Pose& b,
                        const std::optional<Vec6>& seed, BiasTracker* bias, bool update_bias) {
  Feedback f;
  const Vec6 corrected = bias != nullptr ? Vec6(a_avg - bias->bias()) : a_avg;
  f.a = corrected;
  const double n = std::max(1, samples);
  // The variances only: cross-covariances from 5–20 samples are mostly noise and leave the matrix
  // rank deficient (n − 1 < 6). Each σ is floored at 1 % of the sensor's per-sample σ over √n, so
  // a channel that did not move (or noise-free input) still gives a positive definite Σ.
  Vec6 var = a_cov ? Vec6(a_cov->diagonal()) : Vec6(config.sample_std.array().square() / n);
  const Vec6 floor = config.sample_std.array().square() * 1e-4 / n;
  var = var.cwiseMax(floor);
  const Mat6 measured_cov = var.asDiagonal();
  const Mat6 cov = bias != nullptr ? Mat6(measured_cov + bias->covariance()) : measured_cov;
  const Vec6 s = rod::normalise(p, Vec6::Ones());
  f.covariance = cov;
  f.resolution = std::sqrt((s.asDiagonal() * cov * s.asDiagonal()).trace());
  if (!config.enabled) {
    f.ok = corrected.allFinite();
    if (!f.ok) f.error = "averaged wire state is not finite";
    return f;
  }
  estimation::FusionInput in;
  in.wrench = corrected;
  in.wrench_cov = cov;
  in.pose = b;
  in.pose_cov = estimation::pose_covariance(config.pose_std_rad, config.pose_std_m);
  estimation::FusionOptions o;
  o.forward = model_options(load);
  o.seed = seed;
  const auto r = estimation::fuse_pose_wrench(p, in, o);
  if (!r.ok) {
    f.error = "fusion: " + r.error;
    return f;
  }
  f.ok = true;
  f.chi2 = r.chi2;
  f.consistent = r.consistent;
  if (!r.consistent) return f;  // contact or model error: the wrench as measured shows it
  f.fused = true;
  f.a = r.a;
  f.covariance = r.covariance;
  f.resolution = r.resolution;
  if (bias != nullptr && update_bias) bias->update(a_avg, measured_cov, r.a, r.covariance);
  return f;
}

}  // namespace ftwire::control
