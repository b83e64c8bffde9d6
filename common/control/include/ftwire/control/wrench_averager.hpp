#pragma once
/// @file Mean of the wire-state samples ã (N·m, N) taken at rest: the controller's feedback, with
/// the covariance of that mean estimated from the samples themselves.
///
/// Fixed rule: the first n samples. Adaptive rule (AveragingRule::max_samples > n): from n on,
/// stop as soon as the standard error of the mean, in the normalised metric of rod/metric.hpp,
/// is below `target_resolution`, or at max_samples. A soft wire (large noise in its normalised
/// units) then averages longer than a stiff one, for the same precision.
///
/// The samples come through the sensing low-pass filter, so neighbours are correlated and the
/// naive Σ/n underestimates the variance of the mean. Per channel the lag-1 autocorrelation ρ
/// (bias-corrected for the sample size, clamped to [0, 0.95]) of an AR(1) model inflates it: var(mean) =
/// σ²/n·(1 + ρ)/(1 − ρ).
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

/// When the averaged feedback of one step is complete.
struct AveragingRule {
  int samples = 5;                 ///< n: fewest samples (all of them with the fixed rule)
  int max_samples = 0;             ///< > n: adaptive; the most samples of one average
  double target_resolution = 0.0;  ///< adaptive: standard error of the mean to reach (normalised)
  Vec6 scale = Vec6::Ones();       ///< normalising factors (rod::normalise of ones: L/c2, L²/c2)
};

class WrenchAverager {
 public:
  /// Averages exactly `n` ≥ 1 samples.
  explicit WrenchAverager(int n = 1);
  explicit WrenchAverager(const AveragingRule& rule);
  /// Adds a sample; a non-finite one is refused (false) and not counted. Samples after the
  /// average is complete are ignored (the feedback of one step is the samples right after the
  /// arm settled).
  bool add(const Vec6& a);
  void reset();
  [[nodiscard]] int count() const { return static_cast<int>(samples_.size()); }
  [[nodiscard]] int target() const { return rule_.samples; }
  [[nodiscard]] bool ready() const { return complete_; }
  /// Mean of the samples (N·m, N), or nothing before the average is complete.
  [[nodiscard]] std::optional<Vec6> mean() const;
  /// Covariance of that mean, (N·m, N)², AR(1)-corrected; nothing before complete or with fewer
  /// than 3 samples (then the caller's noise model must stand in).
  [[nodiscard]] std::optional<Mat6> mean_covariance() const;
  /// Mean and covariance of the mean of the samples so far, complete or not (nothing below 3
  /// samples): a running estimate, e.g. of a wire at rest.
  [[nodiscard]] std::optional<std::pair<Vec6, Mat6>> so_far() const;
  /// √trace of mean_covariance() in the normalised metric (rule's scale), or nothing.
  [[nodiscard]] std::optional<double> resolution() const;

 private:
  [[nodiscard]] std::optional<Mat6> covariance_now() const;
  [[nodiscard]] double normalised_trace(const Mat6& cov) const;  ///< trace(S·cov·S)
  AveragingRule rule_;
  std::vector<Vec6> samples_;
  bool complete_ = false;
};

}  // namespace ftwire::control
