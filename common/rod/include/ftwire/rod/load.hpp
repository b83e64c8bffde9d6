#pragma once
/// @file The distributed load of a wire under its own weight, in the frame the rod model wants.
///
/// The rod model (forward.hpp, ForwardOptions::load) takes a force per unit length w (N/m)
/// expressed in the **base wire frame**. For a wire of line density ρA (kg/m) under gravity
/// g_world (m/s², world frame) held by a base gripper whose wire frame has pose T_wb in the
/// world, w = ρA · R_wbᵀ g_world: the base gripper's orientation decides which way the wire sags.
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Standard gravity, m/s².
inline constexpr double kStandardGravity = 9.80665;

/// g (m/s²) in the base wire frame for a base wire frame with pose `base_in_world`: R_wbᵀ·g_world.
inline Vec3 gravity_in_base(const Pose& base_in_world, const Vec3& gravity_world) {
  return base_in_world.linear().transpose() * gravity_world;
}

/// Weight per unit length w = ρA·g (N/m) for line density `rho_a` (kg/m) and g (m/s²), in the
/// frame g is given in.
inline Vec3 weight(double rho_a, const Vec3& gravity) { return rho_a * gravity; }

}  // namespace ftwire::rod
