#pragma once
/// @file Sensor frame → base gripper's wire frame (origin at the wire's base point, x along the
/// wire tangent).
///
/// With R = R_wire_sensor (sensor axes expressed in the wire frame) and p = position of the
/// sensor origin in the wire frame (m), a wrench measured about the sensor origin becomes
///   f_w = R f_s,   τ_w = R τ_s + p × (R f_s)
/// (moving the reference point from the sensor origin to the wire's base point).
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct FrameTransformConfig {
  Mat3 R_wire_sensor = Mat3::Identity();  ///< sensor orientation in the wire frame (proper rotation)
  Vec3 p_wire_sensor = Vec3::Zero();      ///< sensor origin in the wire frame, m

  /// Reference hardware (thesis): sensor z along the wire (wire x), sensor x → wire y,
  /// sensor y → wire z, sensor origin 0.11 m behind the wire's base point: p = (−0.11, 0, 0).
  static FrameTransformConfig reference_hardware();
  /// Error if R is not a rotation (|RᵀR − I| > 1e-6 or det ≤ 0) or a value is non-finite.
  [[nodiscard]] std::optional<std::string> validate() const;
};

class FrameTransform {
 public:
  explicit FrameTransform(const FrameTransformConfig& config = {});  ///< throws std::invalid_argument

  /// Sensor-frame (τ, f) → wire-frame (τ, f), N·m and N.
  [[nodiscard]] Vec6 apply(const Vec6& w_sensor) const { return matrix_ * w_sensor; }
  /// The 6×6 wrench transform [[R, p̂R], [0, R]] (= Ad_Tᵀ⁻¹ for (τ, f) wrenches).
  [[nodiscard]] const Mat6& matrix() const { return matrix_; }
  [[nodiscard]] const FrameTransformConfig& config() const { return config_; }

 private:
  FrameTransformConfig config_;
  Mat6 matrix_;
};

}  // namespace ftwire::sensing
