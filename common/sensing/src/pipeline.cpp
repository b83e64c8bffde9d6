#include "ftwire/sensing/pipeline.hpp"

#include <limits>
#include <stdexcept>

#include "ftwire/sensing/flags.hpp"

namespace ftwire::sensing {

std::optional<std::string> PipelineConfig::validate() const {
  if (auto e = faults.validate()) return e;
  if (auto e = gravity.validate()) return e;
  if (auto e = tare.validate()) return e;
  if (auto e = frame.validate()) return e;
  if (auto e = filter.validate()) return e;
  if (calibration.source == CalibrationConfig::Source::kLinear &&
      (!calibration.gain.allFinite() || !calibration.offset.allFinite()))
    return std::string("calibration.gain and calibration.offset must be finite");
  if (calibration.source == CalibrationConfig::Source::kFile && calibration.file.empty())
    return std::string("calibration.file must be set when calibration.type is 'file'");
  return std::nullopt;
}

namespace {
const PipelineConfig& checked(const PipelineConfig& c) {
  if (auto e = c.validate()) throw std::invalid_argument("sensing config: " + *e);
  return c;
}
}  // namespace

Pipeline::Pipeline(const PipelineConfig& config)
    : config_(checked(config)),
      faults_(config.faults),
      gravity_(config.gravity),
      tare_(config.tare),
      frame_(config.frame),
      filter_(config.filter) {
  switch (config.calibration.source) {
    case CalibrationConfig::Source::kNone:
      break;
    case CalibrationConfig::Source::kLinear:
      calibration_ = std::make_shared<LinearCalibration>(config.calibration.gain, config.calibration.offset);
      break;
    case CalibrationConfig::Source::kFile: {
      std::string error;
      std::shared_ptr<const Calibration> cal = load_calibration(config.calibration.file, error);
      if (!cal) throw std::invalid_argument("sensing config: " + error);
      calibration_ = std::move(cal);
      break;
    }
  }
}

std::unique_ptr<Pipeline> Pipeline::create(const PipelineConfig& config, std::string& error) {
  try {
    return std::make_unique<Pipeline>(config);
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
}

bool Pipeline::set_base_orientation(const Mat3& R_world_wire) {
  if (!R_world_wire.allFinite()) return false;
  if ((R_world_wire.transpose() * R_world_wire - Mat3::Identity()).norm() > 1e-6 ||
      R_world_wire.determinant() <= 0.0)
    return false;
  R_world_sensor_ = R_world_wire * config_.frame.R_wire_sensor;
  return true;
}

ProcessedSample Pipeline::process(const WrenchSample& s) {
  ProcessedSample out;
  out.stamp_ns = s.stamp_ns;
  out.sequence = s.sequence;
  out.raw = s.wrench;
  std::uint32_t flags = s.flags;

  // Restart the stateful steps after a silence: old state says nothing about the new stream.
  if (last_ && faults_.is_stale(s.stamp_ns)) {
    filter_.reset();
    faults_.reset_window();
  }
  flags |= faults_.check(s, out.saturated_axes);

  Vec6 w = s.wrench;
  if (gravity_.enabled()) {
    if (R_world_sensor_)
      w = gravity_.apply(w, *R_world_sensor_);
    else
      flags |= kFlagNoOrientation;
  }
  w = tare_.apply(w, flags);
  w = frame_.apply(w);
  if (calibration_) w = calibration_->apply(w);
  if (!w.allFinite()) flags |= kFlagNonFinite;
  constexpr std::uint32_t kBypass = kFlagNonFinite | kFlagSpike | kFlagSaturated;
  if ((flags & kBypass) == 0) w = filter_.apply(w);

  out.wrench = w;
  out.flags = flags;
  last_ = out;
  last_heartbeat_ns_.reset();
  return out;
}

std::optional<ProcessedSample> Pipeline::check_stale(std::int64_t now_ns) {
  if (!faults_.is_stale(now_ns)) return std::nullopt;
  const auto period = static_cast<std::int64_t>(config_.faults.stale_timeout_s * 1e9);
  if (last_heartbeat_ns_ && now_ns - *last_heartbeat_ns_ < period) return std::nullopt;
  last_heartbeat_ns_ = now_ns;
  ProcessedSample hb;
  if (last_) {
    hb = *last_;
  } else {
    hb.wrench.setConstant(std::numeric_limits<double>::quiet_NaN());
    hb.raw = hb.wrench;
    hb.flags = kFlagNonFinite;
  }
  hb.stamp_ns = now_ns;
  hb.flags |= kFlagStale;
  return hb;
}

}  // namespace ftwire::sensing
