#pragma once
/// @file One identification sample: a synchronised pair (wire state ã, second-gripper pose b̃).
#include <optional>
#include <string>

#include "ftwire/geometry/types.hpp"

namespace ftwire::identification {

using geometry::Mat3;
using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// A measured pair taken at one instant (thesis §4.1.2).
struct Sample {
  /// Time stamp, s (any origin; only the order matters). Samples are expected in time order.
  double t = 0.0;
  /// Wire state ã = μ(0) = (τ1, τ2, τ3, f1, f2, f3): torque first, N·m then N, in the base
  /// gripper's wire frame (DESIGN.md §3): what an ideal sensor at the wire's base reads.
  Vec6 a = Vec6::Zero();
  /// b̃ ∈ SE(3): pose of the second gripper's wire frame in the base gripper's wire frame
  /// (translation in m).
  Pose b = Pose::Identity();
  /// Gravity in the base wire frame at this sample, m/s² (R_world_baseᵀ·g_world, from the base
  /// gripper's orientation). Used only by the gravity-aware model (gravity.hpp); when absent
  /// that model uses GravityModel::gravity_base.
  std::optional<Vec3> gravity_base;
};

/// Returns why `s` cannot be used (non-finite time, wrench or pose, or a rotation part that is
/// not orthonormal to 1e-6, non-finite gravity), nothing if it is valid. Samples are checked before they are
/// stored, so a NaN never reaches the optimiser.
[[nodiscard]] std::optional<std::string> validate(const Sample& s);

}  // namespace ftwire::identification
