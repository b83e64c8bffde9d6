#pragma once
/// @file The F/T sensor's slowly drifting bias β (N·m, N; base wire frame), tracked from the
/// disagreement of the wrench with the measured pose.
///
/// Why: the sensor drifts (a random walk, ≈ 5·10⁻³ N/√s on a force axis), and on the soft 2 mm
/// wire 0.04 N of drift after a minute is 0.5 in the normalised metric — in the directions of a
/// that the pose leaves loose, the wrench alone decides, so its bias goes straight into the shape
/// (the 2 mm demo: 12–24 mm at some goals with drift, 1.5–2 mm without). The wrench measures
/// ã = a + β + n. With a Gaussian prior β ~ N(β̄, P), the fusion takes ã − β̄ with covariance
/// Σ_ã + P (β marginalised: the linear term drops out exactly), and then
///
///     β̄ ← β̄ + G·(ã − β̄ − â),  P ← P − G·P + G·Σ_â·Gᵀ,  G = P·(P + Σ_ã)⁻¹,
///
/// the Gaussian posterior of β given â (the pose enters only through a). Between updates P grows
/// by diag(drift²)·Δt. As the gripper visits different configurations, the pose observes
/// different directions of a, and so of β.
#include <cstdint>
#include <optional>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

class BiasTracker {
 public:
  /// `initial_std`: σ of β at the start (N·m ×3, N ×3), e.g. the tare's uncertainty;
  /// `drift_std`: random-walk σ per √s (N·m/√s ×3, N/√s ×3). All must be finite and ≥ 0.
  BiasTracker(const Vec6& initial_std, const Vec6& drift_std);

  /// Grows P to time t (ns of one monotonic clock); the first call only sets the time.
  void predict(std::int64_t t_ns);
  [[nodiscard]] const Vec6& bias() const { return bias_; }
  [[nodiscard]] const Mat6& covariance() const { return cov_; }
  /// The posterior update after a fusion of ã (with Σ_ã) gave â (with Σ_â); all (N·m, N)².
  /// A non-finite input leaves the state as it was (false).
  bool update(const Vec6& a_measured, const Mat6& a_measured_cov, const Vec6& a_fused,
              const Mat6& a_fused_cov);
  /// Forgets what was learnt (P back to the initial one).
  void reset();

 private:
  Vec6 initial_var_;
  Vec6 drift_var_;  ///< per s
  Vec6 bias_ = Vec6::Zero();
  Mat6 cov_;
  std::optional<std::int64_t> t_ns_;
};

}  // namespace ftwire::control
