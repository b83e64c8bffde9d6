#include "ftwire/sensing/frame_transform.hpp"

#include <stdexcept>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sensing {

FrameTransformConfig FrameTransformConfig::reference_hardware() {
  FrameTransformConfig c;
  // Columns: sensor x, y, z expressed in the wire frame.
  c.R_wire_sensor << 0, 0, 1,  //
      1, 0, 0,                 //
      0, 1, 0;
  c.p_wire_sensor = Vec3(-0.11, 0.0, 0.0);
  return c;
}

std::optional<std::string> FrameTransformConfig::validate() const {
  if (!R_wire_sensor.allFinite() || !p_wire_sensor.allFinite())
    return "frame: rotation and offset must be finite";
  const double orth = (R_wire_sensor.transpose() * R_wire_sensor - Mat3::Identity()).norm();
  if (orth > 1e-6 || R_wire_sensor.determinant() <= 0.0)
    return "frame.rotation is not a proper rotation (|RᵀR − I| = " + std::to_string(orth) +
           ", det = " + std::to_string(R_wire_sensor.determinant()) + ")";
  return std::nullopt;
}

FrameTransform::FrameTransform(const FrameTransformConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
  const Mat3& R = config.R_wire_sensor;
  matrix_.setZero();
  matrix_.topLeftCorner<3, 3>() = R;
  matrix_.topRightCorner<3, 3>() = geometry::hat(config.p_wire_sensor) * R;
  matrix_.bottomRightCorner<3, 3>() = R;
}

}  // namespace ftwire::sensing
