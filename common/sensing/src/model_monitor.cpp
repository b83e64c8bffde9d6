#include "ftwire/sensing/model_monitor.hpp"

#include <cmath>
#include <stdexcept>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sensing {

std::optional<std::string> ModelMonitorConfig::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(rotation_threshold_rad)) return "model_monitor.rotation_threshold_rad must be > 0";
  if (!pos(translation_threshold_m)) return "model_monitor.translation_threshold_m must be > 0";
  if (!std::isfinite(sustain_s) || sustain_s < 0.0) return "model_monitor.sustain_s must be >= 0";
  if (!std::isfinite(clear_s) || clear_s < 0.0) return "model_monitor.clear_s must be >= 0";
  if (!(hysteresis > 0.0 && hysteresis <= 1.0)) return "model_monitor.hysteresis must be in (0, 1]";
  if (!pos(max_gap_s)) return "model_monitor.max_gap_s must be > 0";
  return std::nullopt;
}

ModelMonitor::ModelMonitor(const ModelMonitorConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
}

void ModelMonitor::reset() {
  alarm_ = false;
  last_ns_.reset();
  above_since_ns_.reset();
  below_since_ns_.reset();
}

ModelResidual ModelMonitor::update(std::int64_t stamp_ns, const Pose& predicted_b, const Pose& measured_b) {
  ModelResidual r;
  r.stamp_ns = stamp_ns;
  r.alarm = alarm_;
  if (!predicted_b.matrix().allFinite() || !measured_b.matrix().allFinite()) return r;
  const auto e = geometry::pose_error(measured_b, predicted_b);
  r.valid = std::isfinite(e.rotation_rad) && std::isfinite(e.translation_m);
  if (!r.valid) return r;
  r.rotation_rad = e.rotation_rad;
  r.translation_m = e.translation_m;

  if (last_ns_ && static_cast<double>(stamp_ns - *last_ns_) > config_.max_gap_s * 1e9) {
    above_since_ns_.reset();
    below_since_ns_.reset();
  }
  last_ns_ = stamp_ns;

  r.above =
      r.rotation_rad > config_.rotation_threshold_rad || r.translation_m > config_.translation_threshold_m;
  const bool below = r.rotation_rad < config_.hysteresis * config_.rotation_threshold_rad &&
                     r.translation_m < config_.hysteresis * config_.translation_threshold_m;
  if (r.above) {
    if (!above_since_ns_) above_since_ns_ = stamp_ns;
  } else {
    above_since_ns_.reset();
  }
  if (below) {
    if (!below_since_ns_) below_since_ns_ = stamp_ns;
  } else {
    below_since_ns_.reset();
  }
  if (above_since_ns_) r.above_for_s = static_cast<double>(stamp_ns - *above_since_ns_) * 1e-9;
  if (!alarm_ && above_since_ns_ && r.above_for_s >= config_.sustain_s) {
    alarm_ = true;
    r.raised = true;
  } else if (alarm_ && below_since_ns_ &&
             static_cast<double>(stamp_ns - *below_since_ns_) * 1e-9 >= config_.clear_s) {
    alarm_ = false;
    r.cleared = true;
  }
  r.alarm = alarm_;
  return r;
}

}  // namespace ftwire::sensing
