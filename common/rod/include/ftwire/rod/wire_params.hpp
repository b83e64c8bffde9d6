#pragma once
/// @file Physical parameters of an elastic wire (Kirchhoff rod).
#include <optional>
#include <string>

#include "ftwire/geometry/types.hpp"

namespace ftwire::rod {

using geometry::Mat3;
using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// Wire parameters η and geometry.
struct WireParams {
  /// Stiffness (c1 torsion, c2 bending about body y, c3 bending about body z), N·m².
  Vec3 c{0.042, 0.055, 0.055};
  /// Length, m.
  double L = 0.82;
  /// Intrinsic (rest) curvature û in the body frame, 1/m. Energy ½ Σ c_i (u_i − û_i)².
  Vec3 u_rest = Vec3::Zero();
  /// Cross-section radius, m (self-intersection and collision checks).
  double radius = 0.001;

  /// Returns an error message if a parameter is non-finite or out of range, nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

}  // namespace ftwire::rod
