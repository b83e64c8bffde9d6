#pragma once
/// @file Aligns wrench samples with the arm's measured motion, so that the collision detector
/// can subtract the wrench change the motion explains (MotionHint::predicted_delta).
///
/// Why: without a prediction, a moving arm changes the wrench as much as a contact does, and the
/// detector must use its large threshold_moving, which misses most contacts on a stiff wire. The
/// arm's state (gripper pose b, `moving`, stamped) arrives every 1/truth_rate_hz (20 ms) and
/// on another path than the wrench (the wire state goes through ftwire-sensing first), so it may
/// come before or after the samples of its tick; attaching a prediction to samples as arm states
/// arrive would misplace the motion by up to one period (40 % of a 50 ms jump window). So the
/// aligner keeps the recent arm states (history_s), a sample waits until an arm state at least
/// as new is known, b is interpolated to each sample's stamp, and
///
///   δa_s = J(a)⁻¹ · (ξ(t_s) − ξ(t_{s−1})),   ξ(t) = α(t) · log(b_{k−1}⁻¹ · b_k) on (t_{k−1}, t_k],
///
/// with α = (t − t_{k−1}) / (t_k − t_{k−1}) and ξ the body twist (ω rad, v m) at b (DESIGN.md §3,
/// b_{i+1} = b_i · exp(δb)). J(a) = ∂b/∂a (rad and m per N·m and N, base wire frame) comes with
/// each arm state: the caller evaluates its wire model at the latest wrench.
///
/// Fallbacks (never a wrong prediction): a sample that waits longer than max_wait_s (arm state
/// late, arm peer dead), a sample older than the arm-state history, an interval whose arm state
/// has no J, an ill-conditioned J or an arm-state gap longer than max_interval_s: the sample is
/// released without a prediction and with the last known `moving` flag, so the detector judges it
/// with threshold_moving when the arm moved.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/low_pass_filter.hpp"
#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct MotionAlignmentConfig {
  double max_wait_s = 0.1;      ///< longest a sample waits for an arm state, s (≥ the arm-state period)
  double max_interval_s = 0.2;  ///< longer gaps between arm states get no prediction, s
  double max_condition = 1e8;   ///< J with a larger 2-norm condition number gives no prediction
  double history_s = 1.0;       ///< arm states kept for samples that arrive late, s
  /// The low-pass filter the wrench went through (the sensing pipeline's): the prediction is
  /// filtered alike, so that it lags the motion as the measurement does (a 20 Hz Butterworth at
  /// 100 Hz delays by ≈ 11 ms, a steady motion's wrench rate times that is left over otherwise).
  LowPassConfig filter;
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// One arm state as the aligner needs it.
struct ArmMotionState {
  std::int64_t stamp_ns = 0;  ///< the samples' clock, ns
  Pose b = Pose::Identity();  ///< measured second-gripper wire frame in the base wire frame, m
  bool moving = false;
  /// J(a) = ∂b/∂a at the latest wrench (body twist ω rad, v m per δa in N·m, N). Unset: the
  /// interval that ends at this state gets no prediction.
  std::optional<Mat6> jacobian;
};

/// A sample ready for the detector, with the hint to feed it with.
struct AlignedSample {
  ProcessedSample sample;
  MotionHint hint;
};

class MotionAligner {
 public:
  explicit MotionAligner(const MotionAlignmentConfig& config = {});  ///< throws std::invalid_argument

  /// Queues a sample (stamps increasing). Appends to `out`, in stamp order, the samples that are
  /// due: those an arm state already covers, and every queued sample older than max_wait_s
  /// before this one (without a prediction).
  void add_sample(const ProcessedSample& s, std::vector<AlignedSample>& out);
  /// Records an arm state and appends to `out` the queued samples it covers (stamp ≤ its stamp),
  /// each with its share of its interval's predicted wrench change. An arm state not newer than
  /// the previous one, or with a non-finite pose, is ignored (returns false).
  bool add_arm_state(const ArmMotionState& st, std::vector<AlignedSample>& out);
  /// Releases every queued sample without a prediction (e.g. on shutdown).
  void flush(std::vector<AlignedSample>& out);
  void reset();
  [[nodiscard]] std::size_t queued() const { return queue_.size(); }

 private:
  /// An arm state and the interval (previous state, this one] it closes.
  struct Interval {
    std::int64_t stamp_ns = 0;
    bool moving = false;                   ///< either end moving
    std::optional<Vec6> delta;             ///< predicted wrench change over the interval, N·m and N
    Vec6 cumulative_start = Vec6::Zero();  ///< chain's cumulative prediction at the interval start
    std::uint64_t chain = 0;               ///< intervals with predictions in an unbroken row share a chain
  };
  void release_unpredicted(const ProcessedSample& s, std::vector<AlignedSample>& out);
  void release_covered(std::vector<AlignedSample>& out);
  /// First kept arm state with stamp ≥ t (the interval that holds t, unless begin()).
  [[nodiscard]] std::deque<Interval>::const_iterator find_interval(std::int64_t t) const;
  /// The chain's cumulative prediction at t inside interval `it` (which has a delta), N·m and N.
  static Vec6 cumulative_at(const std::deque<Interval>::const_iterator& it, std::int64_t t);

  MotionAlignmentConfig config_;
  std::deque<ProcessedSample> queue_;
  std::deque<Interval> intervals_;  ///< oldest first; front() is the first state (no interval)
  std::optional<ArmMotionState> last_arm_;
  std::uint64_t next_chain_ = 1;
  /// Passes a released sample's raw predicted change through the filter; returns the filtered one.
  Vec6 filtered(const Vec6& raw_delta);
  LowPassFilter filter_;
  Vec6 raw_cumulative_ = Vec6::Zero();       ///< Σ raw predicted changes of released samples
  Vec6 filtered_cumulative_ = Vec6::Zero();  ///< its filtered value at the last released sample
  /// Stamp of the newest released sample, ns: a delta is the chain's cumulative prediction since
  /// then, so no motion is counted twice.
  std::optional<std::int64_t> last_stamp_;
};

}  // namespace ftwire::sensing
