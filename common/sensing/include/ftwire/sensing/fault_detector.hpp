#pragma once
/// @file Per-sample fault tests on the RAW sensor-frame wrench → flag bitmask (flags.hpp).
///
/// - kFlagNonFinite: any component NaN/±Inf.
/// - kFlagSaturated: |w_i| ≥ saturation_i for some axis i (ProcessedSample::saturated_axes
///   tells which).
/// - kFlagSpike: robust jump test against the previous `spike_window` finite samples: per
///   axis, median m (upper median for an even window) and σ̂ = 1.4826 · MAD; spike if |w_i − m| >
///   spike_threshold · max(σ̂, floor_i) on any axis. All finite samples enter the window, so a real step is
///   accepted after about window/2 samples while an isolated outlier is always flagged.
/// - kFlagStale: see is_stale() (the pipeline emits the stale heartbeat).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct FaultConfig {
  /// Per-axis saturation limits of the raw reading (τx, τy, τz, fx, fy, fz), N·m and N; +inf
  /// disables the test on an axis.
  Vec6 saturation = Vec6::Constant(std::numeric_limits<double>::infinity());
  bool spike_enabled = true;
  int spike_window = 7;          ///< previous samples in the robust window (≥ 3), 0 disables
  double spike_threshold = 8.0;  ///< robust sigmas (> 0)
  /// Noise floor per axis for σ̂ (N·m, N): stops a quantised, near-constant signal (MAD = 0)
  /// from flagging every least-significant-bit change.
  Vec6 spike_floor = (Vec6() << 0.002, 0.002, 0.002, 0.02, 0.02, 0.02).finished();
  double stale_timeout_s = 0.1;  ///< no sample for this long → stale, s (> 0)
  [[nodiscard]] std::optional<std::string> validate() const;
};

class FaultDetector {
 public:
  explicit FaultDetector(const FaultConfig& config = {});  ///< throws std::invalid_argument

  /// Tests one raw sample (sensor frame). Returns the flags found; `saturated_axes` gets the
  /// per-axis saturation bits. Updates the spike window and the last stamp.
  std::uint32_t check(const WrenchSample& s, std::uint8_t& saturated_axes);
  /// True if no sample was checked for longer than stale_timeout_s before `now_ns` (sample
  /// clock); false before the first sample unless start_clock() was called.
  [[nodiscard]] bool is_stale(std::int64_t now_ns) const;
  /// Starts the staleness clock without a sample (a stream that never starts becomes stale).
  void start_clock(std::int64_t now_ns) {
    last_stamp_ns_ = now_ns;
    has_stamp_ = true;
  }
  /// Forgets the spike window (e.g. after a stale period).
  void reset_window() {
    count_ = 0;
    head_ = 0;
  }
  [[nodiscard]] std::int64_t last_stamp_ns() const { return last_stamp_ns_; }
  [[nodiscard]] const FaultConfig& config() const { return config_; }

 private:
  FaultConfig config_;
  std::vector<Vec6> window_;  ///< ring buffer of raw samples
  int count_ = 0, head_ = 0;
  std::int64_t last_stamp_ns_ = 0;
  bool has_stamp_ = false;
  std::vector<double> scratch_;  ///< per-axis sort buffer
};

}  // namespace ftwire::sensing
