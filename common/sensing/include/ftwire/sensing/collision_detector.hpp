#pragma once
/// @file Collision detection (thesis §4.2.5): a collision shows as a large change of the wire
/// wrench in a short time that the arm's motion does not explain.
///
/// Rule (all in normalised units â = (τ / torque_scale, f / force_scale), by default
/// torque_scale = c2/L, force_scale = c2/L², the A-space metric of rod/metric.hpp):
///   reference r = the oldest accepted sample with t − t_r ≤ window_s,
///   jump      Δ = mean â of the newest k accepted samples − mean â of the oldest k in the
///               window (k = average_samples, reduced to half the window's samples when fewer;
///               k = 1: â(t) − â(r)),
///   explained Δ_pred = Σ predicted δâ over (t_r, t]  (MotionHint::predicted_delta, J⁻¹ δb),
///   unexplained e = Δ − Δ_pred;
///   threshold θ = threshold                 if a prediction was given or the arm is still,
///               = threshold_moving          if the arm moves and no prediction was given;
///   event when |e| > θ while armed. After an event the detector disarms and re-arms once
///   |e| < rearm_fraction·θ and at least holdoff_s has passed (one collision → one event).
/// Late motion information: the arm's `moving` flag reaches the detector with a delay (ftwire-shape
/// gets it from ArmState at truth_rate_hz, e.g. every 20 ms), so the first samples of a motion
/// would be judged with the still threshold. When the hint carries the stamp of the arm state it
/// comes from (MotionHint::state_stamp_ns), a crossing of the still threshold that does not
/// also cross threshold_moving is held until an arm state at least as new as the sample
/// arrives: still → the event is emitted (stamped with the crossing sample), moving → dropped
/// (the motion may explain it). A crossing of threshold_moving is emitted at once.
/// Noise-relative thresholds (noise_sigmas = z > 0): the thresholds above are floors, raised to
///   θ = max(threshold, z·σ_e),  θ_moving = threshold_moving · θ / threshold,
/// with σ_e the RMS of |e| over the samples judged with the still threshold (arm still, or its
/// motion predicted) that stayed below θ (all of the first 10), averaged with time constant
/// noise_time_s. Why: the
/// normalised units scale with the wire's stiffness, not with the sensor's noise, so one fixed
/// θ is either blind on a stiff wire (the 3 mm Nitinol's noise is 0.12 units) or raises alarms
/// on a soft one (the 2 mm wire's is 0.6). Until noise_warmup_samples have been averaged, no
/// event is raised.
/// Samples with a flag of ignore_flags are skipped (default: non-finite, spike, stale, no
/// orientation), so an isolated spike never raises a collision; a genuine step passes the
/// spike test after about spike_window/2 samples, which bounds the detection delay.
#include <cmath>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct CollisionConfig {
  double torque_scale_nm = 0.055 / 0.82;         ///< N·m per normalised unit (c2/L)
  double force_scale_n = 0.055 / (0.82 * 0.82);  ///< N per normalised unit (c2/L²)
  double window_s = 0.05;                        ///< span of the jump test, s
  double threshold = 1.0;                        ///< |e| threshold, normalised (arm still / predicted)
  /// Arm moving without a prediction, normalised; also applies until window_s after such motion
  /// (the jump over the window still contains it).
  double threshold_moving = 3.0;
  double rearm_fraction = 0.5;     ///< re-arm below this fraction of θ (0, 1]
  double holdoff_s = 0.5;          ///< minimum time between two events, s
  int average_samples = 1;         ///< k ≥ 1: samples averaged at each end of the jump (noise ÷ √k)
  double max_hold_s = 0.1;         ///< a held still-threshold crossing is emitted after this long anyway, s
  double noise_sigmas = 0.0;       ///< z of the noise-relative thresholds; 0 = fixed thresholds
  double noise_time_s = 10.0;      ///< time constant of the noise estimate σ_e, s
  int noise_warmup_samples = 100;  ///< samples averaged before the first event (z > 0)
  std::uint32_t ignore_flags = kFlagNonFinite | kFlagSpike | kFlagStale | kFlagNoOrientation;

  /// Scales from the wire's bending stiffness c2 (N·m²) and length L (m).
  static CollisionConfig for_wire(double c2, double L);
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// What the arm did between the previous sample and this one.
struct MotionHint {
  bool arm_moving = false;
  /// Wrench change (τ, f), N·m and N, wire frame, that the arm's motion since the previous
  /// sample explains (δa = J(a)⁻¹ δb). Unset: no prediction.
  std::optional<Vec6> predicted_delta;
  /// Stamp (ns, the samples' clock) of the arm state `arm_moving` was read from. Unset: the flag
  /// is taken as current (no holding of still-threshold crossings).
  std::optional<std::int64_t> state_stamp_ns;
};

struct CollisionEvent {
  std::int64_t stamp_ns = 0;            ///< sample that crossed the threshold, ns
  std::int64_t reference_stamp_ns = 0;  ///< reference sample of the jump, ns
  /// Unexplained jump of the crossing sample against the reference (mean of the oldest k), N·m, N
  /// (wire frame); with k = 1 it is e.
  Vec6 wrench_jump = Vec6::Zero();
  Vec6 measured_jump = Vec6::Zero();  ///< measured jump of that sample against the reference, N·m, N
  double magnitude = 0.0;             ///< |e| normalised (the test statistic, k-sample means)
  double threshold = 0.0;             ///< θ that was used, normalised
};

class CollisionDetector {
 public:
  explicit CollisionDetector(const CollisionConfig& config = {});  ///< throws std::invalid_argument

  /// Feeds one processed sample (wire frame). Returns an event when the rule fires.
  std::optional<CollisionEvent> update(const ProcessedSample& s, const MotionHint& hint = {});
  /// Latest unexplained jump magnitude |e| (normalised), for tuning/plots.
  [[nodiscard]] double last_magnitude() const { return last_magnitude_; }
  /// Current noise estimate σ_e (normalised; 0 until a sample has been averaged).
  [[nodiscard]] double noise_rms() const { return std::sqrt(noise_ms_); }
  /// Still threshold in use: max(threshold, z·σ_e), or threshold when z = 0.
  [[nodiscard]] double current_threshold() const;
  void reset();

 private:
  struct Entry {
    std::int64_t t;
    Vec6 a_hat;     ///< normalised wrench
    Vec6 pred_hat;  ///< cumulative normalised prediction
  };
  [[nodiscard]] Vec6 normalise(const Vec6& w) const;
  [[nodiscard]] Vec6 denormalise(const Vec6& w) const;

  CollisionConfig config_;
  std::deque<Entry> history_;
  Vec6 cumulative_pred_ = Vec6::Zero();
  bool armed_ = true;
  std::int64_t last_event_ns_ = 0;
  bool had_event_ = false;
  double last_magnitude_ = 0.0;
  double noise_ms_ = 0.0;  ///< running mean of |e|² (normalised²)
  long noise_count_ = 0;
  /// Stamp of the last sample with the arm moving and no prediction: until the window has passed
  /// it, the jump spans motion and is judged with threshold_moving.
  std::optional<std::int64_t> last_unpredicted_motion_ns_;
  /// A still-threshold crossing waiting for an arm state at least as new as its sample.
  std::optional<CollisionEvent> pending_;
  void fire(const CollisionEvent& e, std::optional<CollisionEvent>& out);
};

}  // namespace ftwire::sensing
