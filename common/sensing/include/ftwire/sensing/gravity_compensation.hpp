#pragma once
/// @file Removes the weight of the gripper (everything between the sensor and the wire) from
/// the sensor reading.
///
/// Model: a rigid load of mass m with centre of gravity c (sensor frame, m) hangs on the
/// sensor. Its weight in the sensor frame is f_g = m · R_wsᵀ · g_w (R_ws: sensor orientation in
/// the world, g_w: gravity in the world, m/s²) and its torque about the sensor origin is
/// τ_g = c × f_g. The sensor reads the load's wrench plus the wire's, so compensated =
/// measured − (τ_g, f_g).
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct GravityConfig {
  bool enabled = false;
  double mass_kg = 0.0;                    ///< mass of the gripper below the sensor, kg (≥ 0)
  Vec3 cog_m = Vec3::Zero();               ///< centre of gravity in the SENSOR frame, m
  Vec3 gravity_world{0.0, 0.0, -9.80665};  ///< gravity acceleration in the WORLD frame, m/s²
  [[nodiscard]] std::optional<std::string> validate() const;
};

class GravityCompensation {
 public:
  explicit GravityCompensation(const GravityConfig& config = {});  ///< throws std::invalid_argument

  /// Wrench (τ, f) of the gripper's weight as read by the sensor, sensor frame, N·m and N.
  /// R_world_sensor: orientation of the sensor frame in the world.
  [[nodiscard]] Vec6 load(const Mat3& R_world_sensor) const;
  /// measured − load(R_world_sensor), sensor frame.
  [[nodiscard]] Vec6 apply(const Vec6& measured, const Mat3& R_world_sensor) const {
    return measured - load(R_world_sensor);
  }
  [[nodiscard]] bool enabled() const { return config_.enabled; }
  [[nodiscard]] const GravityConfig& config() const { return config_; }

 private:
  GravityConfig config_;
};

}  // namespace ftwire::sensing
