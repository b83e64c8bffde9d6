#include "ftwire/control/config.hpp"

#include <cmath>
#include <sstream>

namespace ftwire::control {
namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

std::optional<std::string> ControllerConfig::validate() const {
  if (!(std::isfinite(gain) && gain > 0.0 && gain < 2.0)) {
    return "gain K must be in (0, 2) (got " + num(gain) + ")";
  }
  if (!positive(limits.max_translation)) {
    return "max step translation must be > 0 m (got " + num(limits.max_translation) + ")";
  }
  if (!positive(limits.max_rotation)) {
    return "max step rotation must be > 0 rad (got " + num(limits.max_rotation) + ")";
  }
  if (samples < 1) return "samples must be >= 1 (got " + std::to_string(samples) + ")";
  if (max_samples != 0 && max_samples < samples)
    return "max samples must be 0 (fixed n) or >= samples (got " + std::to_string(max_samples) + ")";
  if (refine_samples != 0 && refine_samples < samples)
    return "refine samples must be 0 (off) or >= samples (got " + std::to_string(refine_samples) + ")";
  if (!(target_resolution >= 0.0) || !std::isfinite(target_resolution))
    return "target resolution must be >= 0 (got " + num(target_resolution) + ")";
  if (!(resolution_z >= 0.0) || !std::isfinite(resolution_z))
    return "resolution z must be >= 0 (got " + num(resolution_z) + ")";
  if (!positive(tolerance)) return "tolerance epsilon must be > 0 (got " + num(tolerance) + ")";
  if (!positive(waypoint_tolerance)) {
    return "waypoint tolerance must be > 0 (got " + num(waypoint_tolerance) + ")";
  }
  if (max_steps < 1) return "max steps must be >= 1 (got " + std::to_string(max_steps) + ")";
  if (workspace.enabled) {
    if (!workspace.min.allFinite() || !workspace.max.allFinite() ||
        (workspace.min.array() >= workspace.max.array()).any()) {
      return "workspace box needs finite min < max on every axis";
    }
  }
  if (!(std::isfinite(max_reach) && max_reach > 0.0 && max_reach <= 1.0)) {
    return "max reach must be in (0, 1] of L (got " + num(max_reach) + ")";
  }
  if (open_loop_points < 2) {
    return "open-loop points must be >= 2 (got " + std::to_string(open_loop_points) + ")";
  }
  return loading.validate();
}

std::optional<std::string> Loading::validate() const {
  if (!(std::isfinite(line_density_kg_m) && line_density_kg_m >= 0.0)) {
    return "line density must be >= 0 kg/m (got " + num(line_density_kg_m) + ")";
  }
  if (!gravity_base.allFinite() || gravity_base.norm() > 1e3) {
    return "gravity must be finite with |g| <= 1000 m/s²";
  }
  return std::nullopt;
}

ControllerConfig apply(const ControllerConfig& base, const Overrides& o) {
  ControllerConfig c = base;
  if (o.gain) c.gain = *o.gain;
  if (o.tolerance) c.tolerance = *o.tolerance;
  if (o.max_steps) c.max_steps = *o.max_steps;
  return c;
}

}  // namespace ftwire::control
