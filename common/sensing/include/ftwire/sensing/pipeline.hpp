#pragma once
/// @file The processing chain raw sensor wrench → wire state a, configured by one struct.
///
/// Order per sample (each step is its own class, see its header):
///   1. FaultDetector on the raw sensor-frame sample (non-finite, saturation, spike)
///   2. GravityCompensation (sensor frame; orientation from set_base_orientation())
///   3. Tare (sensor frame; bias of the gravity-compensated signal)
///   4. FrameTransform sensor → wire frame
///   5. Calibration (linear or plugged-in), wire frame
///   6. LowPassFilter. Samples flagged non-finite, spike or saturated bypass the filter (their
///      value is passed on unfiltered, with the flag) so they do not corrupt its state.
/// Flags are only ever added; every input sample yields exactly one output sample.
/// After a silence longer than the stale timeout the filter and the spike window restart.
#include <memory>
#include <optional>
#include <string>

#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/fault_detector.hpp"
#include "ftwire/sensing/frame_transform.hpp"
#include "ftwire/sensing/gravity_compensation.hpp"
#include "ftwire/sensing/low_pass_filter.hpp"
#include "ftwire/sensing/tare.hpp"

namespace ftwire::sensing {

/// Where the calibration comes from.
struct CalibrationConfig {
  enum class Source { kNone, kLinear, kFile };
  Source source = Source::kNone;
  Mat6 gain = Mat6::Identity();  ///< kLinear: a = gain · w + offset (wire frame)
  Vec6 offset = Vec6::Zero();    ///< kLinear: N·m ×3, N ×3
  std::string file;              ///< kFile: calibration file (calibration.hpp), any registered type
};

struct PipelineConfig {
  FaultConfig faults;
  GravityConfig gravity;
  TareConfig tare;
  FrameTransformConfig frame;
  CalibrationConfig calibration;
  LowPassConfig filter;
  /// One-line error naming the key of the first invalid value, nothing when valid (does not
  /// open the calibration file).
  [[nodiscard]] std::optional<std::string> validate() const;
};

class Pipeline {
 public:
  /// Throws std::invalid_argument with one line on a bad config or unreadable calibration file.
  explicit Pipeline(const PipelineConfig& config);
  /// Non-throwing factory: nullptr and `error` set on failure.
  static std::unique_ptr<Pipeline> create(const PipelineConfig& config, std::string& error);

  /// Processes one raw sample. Never throws; problems become flags.
  ProcessedSample process(const WrenchSample& s);

  /// Call periodically (e.g. each driver poll timeout) with the current time in the samples'
  /// clock (ns). While no sample arrived for longer than faults.stale_timeout_s, returns a
  /// heartbeat at most once per timeout period: the last output (NaN if there was none) with
  /// kFlagStale, stamped `now_ns`, same sequence number. Otherwise nothing.
  std::optional<ProcessedSample> check_stale(std::int64_t now_ns);
  /// Starts the staleness clock (so a stream that never starts is reported stale).
  void start_clock(std::int64_t now_ns) { faults_.start_clock(now_ns); }

  /// Latest world orientation of the base gripper's WIRE frame (from the arm state); used by
  /// gravity compensation as R_world_sensor = R_world_wire · R_wire_sensor. Returns false
  /// (and keeps the previous one) if R is not a finite rotation.
  bool set_base_orientation(const Mat3& R_world_wire);
  /// Starts a tare over the next tare.samples valid samples.
  void request_tare() { tare_.request(); }
  /// Replaces the calibration (nullptr = none), e.g. after a new fit or a learned model load.
  void set_calibration(std::shared_ptr<const Calibration> cal) { calibration_ = std::move(cal); }

  [[nodiscard]] const Tare& tare() const { return tare_; }
  [[nodiscard]] const PipelineConfig& config() const { return config_; }

 private:
  PipelineConfig config_;
  FaultDetector faults_;
  GravityCompensation gravity_;
  Tare tare_;
  FrameTransform frame_;
  std::shared_ptr<const Calibration> calibration_;
  LowPassFilter filter_;
  std::optional<Mat3> R_world_sensor_;
  std::optional<ProcessedSample> last_;
  std::optional<std::int64_t> last_heartbeat_ns_;
};

}  // namespace ftwire::sensing
