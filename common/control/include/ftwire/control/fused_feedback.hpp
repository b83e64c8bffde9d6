#pragma once
/// @file The controller's feedback from both measurements at rest: the averaged wrench ã (with
/// the covariance of its mean, wrench_averager.hpp) fused with the measured gripper pose b
/// through the controller's model (estimation/pose_wrench_fusion.hpp), and the resolution of
/// the result, which the stop rule uses (config.hpp, resolution_z).
///
/// Why: on a soft wire the averaged wrench alone scatters by more than the tolerance (Nitinol
/// 2 mm × 820 mm, 10 samples: ≈ 0.3 in the normalised metric), so the controller chases noise
/// and never stops; the pose fixes the equilibrium to a fraction of that.
#include <optional>
#include <string>

#include "ftwire/control/bias_tracker.hpp"
#include "ftwire/control/config.hpp"

namespace ftwire::control {

struct FusionConfig {
  bool enabled = true;         ///< false: ã as is (its resolution from its covariance)
  double pose_std_m = 0.002;   ///< σ of the measured pose b per axis, m (arm calibration + model)
  double pose_std_rad = 0.01;  ///< σ of its rotation per axis, rad
  /// Per-sample σ of the wire state (N·m ×3, N ×3), used when the average has < 3 samples and
  /// its covariance cannot be estimated: Σ_ã = diag(σ²)/n.
  Vec6 sample_std = (Vec6() << 0.002, 0.002, 0.002, 0.05, 0.05, 0.05).finished();
  /// Track the sensor's drifting bias (bias_tracker.hpp): its σ at the start (N·m ×3, N ×3; a
  /// tare averaged over 100 samples: 0.1 of the per-sample noise) and its random walk per √s (a
  /// datasheet-like F/T sensor: 2·10⁻⁴ N·m/√s, 5·10⁻³ N/√s).
  bool track_bias = true;
  Vec6 bias_std = (Vec6() << 2e-4, 2e-4, 2e-4, 5e-3, 5e-3, 5e-3).finished();
  Vec6 drift_std = (Vec6() << 2e-4, 2e-4, 2e-4, 5e-3, 5e-3, 5e-3).finished();
  /// One line naming the first invalid field, or nothing.
  [[nodiscard]] std::optional<std::string> validate() const;
};

struct Feedback {
  bool ok = false;
  std::string error;               ///< one line when !ok (then `a` is ã itself)
  Vec6 a = Vec6::Zero();           ///< feedback wire state, N·m and N, base wire frame
  Mat6 covariance = Mat6::Zero();  ///< covariance of `a`, (N·m, N)²
  double resolution = 0.0;         ///< √trace of that covariance, normalised metric
  bool fused = false;              ///< the pose was used
  /// χ² of the fusion below its threshold. False (a contact, a model error, a pose from another
  /// moment): `a` is ã as measured, so the collision detector and the model monitor see it.
  bool consistent = true;
  double chi2 = 0.0;
};

/// The feedback for averaged ã (N·m, N), the covariance of that mean (if estimated), the number
/// of samples in it, and the measured pose b (base wire frame), for the model p with `load`.
/// `seed`: the previous feedback (warm start). A fusion failure gives ok = false and ã with its
/// own resolution, never a crash.
/// `bias` (optional): the sensor bias tracker; ã − β̄ is fused with covariance Σ_ã + P, and with
/// `update_bias` a consistent fusion updates the tracker (call its predict() first).
Feedback fused_feedback(const rod::WireParams& p, const Loading& load, const FusionConfig& config,
                        const Vec6& a_avg, const std::optional<Mat6>& a_cov, int samples, const Pose& b,
                        const std::optional<Vec6>& seed = std::nullopt, BiasTracker* bias = nullptr,
                        bool update_bias = false);

}  // namespace ftwire::control
