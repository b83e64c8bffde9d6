#include "ftwire/sensing/gravity_compensation.hpp"

#include <cmath>
#include <stdexcept>

namespace ftwire::sensing {

std::optional<std::string> GravityConfig::validate() const {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) return "gravity.mass_kg must be finite and >= 0";
  if (!cog_m.allFinite()) return "gravity.cog_m must be finite";
  if (!gravity_world.allFinite()) return "gravity.gravity_mps2 must be finite";
  return std::nullopt;
}

GravityCompensation::GravityCompensation(const GravityConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
}

Vec6 GravityCompensation::load(const Mat3& R_world_sensor) const {
  Vec6 w = Vec6::Zero();
  if (!config_.enabled) return w;
  const Vec3 f = config_.mass_kg * (R_world_sensor.transpose() * config_.gravity_world);
  w.head<3>() = config_.cog_m.cross(f);
  w.tail<3>() = f;
  return w;
}

}  // namespace ftwire::sensing
