#pragma once
/// @file Model monitor: residual between the second gripper's pose predicted by the wire model
/// (from a) and the one measured from the arm state, with a sustained-threshold alarm.
///
/// Residual: log(b_measured⁻¹ · b_predicted) split into rotation (rad) and translation (m)
/// (geometry::pose_error). A sample is "above" when rotation > rotation_threshold_rad OR
/// translation > translation_threshold_m. Rule:
///   raise the alarm when every sample has been above for at least sustain_s;
///   clear it when every sample has been below hysteresis·thresholds for at least clear_s.
/// A gap between two updates longer than max_gap_s restarts both timers (sustained means
/// observed continuously). Non-finite poses give an invalid residual that changes nothing.
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct ModelMonitorConfig {
  double rotation_threshold_rad = 0.1;    ///< rad
  double translation_threshold_m = 0.02;  ///< m
  double sustain_s = 1.0;                 ///< s above thresholds before the alarm
  double clear_s = 1.0;                   ///< s below hysteresis·thresholds before clearing
  double hysteresis = 0.8;                ///< (0, 1]
  double max_gap_s = 0.5;                 ///< s; a longer gap restarts the timers
  [[nodiscard]] std::optional<std::string> validate() const;
};

struct ModelResidual {
  std::int64_t stamp_ns = 0;
  bool valid = false;          ///< false: a pose was non-finite (residual not computed)
  double rotation_rad = 0.0;   ///< rad
  double translation_m = 0.0;  ///< m
  bool above = false;          ///< this sample exceeds a threshold
  bool alarm = false;          ///< alarm state after this sample
  bool raised = false;         ///< the alarm was raised by this sample (emit the Event once)
  bool cleared = false;        ///< the alarm was cleared by this sample
  double above_for_s = 0.0;    ///< how long the residual has been continuously above, s
};

class ModelMonitor {
 public:
  explicit ModelMonitor(const ModelMonitorConfig& config = {});  ///< throws std::invalid_argument

  /// predicted_b, measured_b: second gripper's wire frame in the base gripper's wire frame.
  ModelResidual update(std::int64_t stamp_ns, const Pose& predicted_b, const Pose& measured_b);
  [[nodiscard]] bool alarm() const { return alarm_; }
  void reset();

 private:
  ModelMonitorConfig config_;
  bool alarm_ = false;
  std::optional<std::int64_t> last_ns_;
  std::optional<std::int64_t> above_since_ns_;
  std::optional<std::int64_t> below_since_ns_;
};

}  // namespace ftwire::sensing
