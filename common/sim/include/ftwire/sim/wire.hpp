#pragma once
/// @file Physical description of the simulated wire: stiffness, length, weight, rest curvature.
///
/// Frames: everything about the wire itself is in the base gripper's wire frame (origin at the
/// wire's base point, body x along the tangent at the base; DESIGN.md §3). Units SI.
#include <optional>
#include <string>

#include "ftwire/geometry/types.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"

namespace ftwire::sim {

using geometry::Mat3;
using geometry::Mat4;
using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// Standard gravity, m/s².
inline constexpr double kStandardGravity = rod::kStandardGravity;

/// A Kirchhoff rod with its own weight.
struct Wire {
  /// Stiffness (c1 torsion, c2 bending about body y, c3 bending about body z), N·m².
  Vec3 c{0.042, 0.055, 0.055};
  /// Length, m.
  double L = 0.82;
  /// Mass per unit length ρA, kg/m.
  double rho_a = 0.0;
  /// Intrinsic (rest) curvature û in the body frame, 1/m. Elastic energy ½ Σ c_i (u_i − û_i)²,
  /// so u = k∘τ + û with k_i = 1/c_i.
  Vec3 u_rest = Vec3::Zero();
  /// Cross-section radius, m (collision capsules and mass from density).
  double radius = 0.001;

  /// First error found ("wire: L must be > 0 and finite, got -1"), nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;

  /// The rod model's parameters (c, L, û, radius) of this wire.
  [[nodiscard]] rod::WireParams params() const;
  /// Its weight per unit length ρA·g (N/m) for g (m/s²) in the base wire frame.
  [[nodiscard]] Vec3 weight(const Vec3& gravity_base) const { return rod::weight(rho_a, gravity_base); }
  /// Options of the one rod model (rod::forward) for this wire under gravity g (m/s², base wire
  /// frame): its weight as the load, J and stability on, 2 points, no self-intersection test;
  /// `steps` 0 = the model's default rule.
  [[nodiscard]] rod::ForwardOptions model_options(const Vec3& gravity_base, int steps = 0) const;
};

/// Mass per unit length ρA = ρ·π·d²/4, kg/m, for a solid round section of diameter d (m) and
/// material density ρ (kg/m³).
double linear_density(double density_kg_m3, double diameter_m);

/// Dimensionless gravity number γ = ρA·g·L³/c2 (g in m/s²): ratio of the weight's bending
/// moment to the bending stiffness. γ ≪ 1: gravity a perturbation; γ ≫ 1: weight dominates.
double gravity_number(const Wire& w, double g = kStandardGravity);

/// Dimensionless wrench â = (τ·L/c2, f·L²/c2), the same scaling as rod::normalise.
Vec6 normalise(const Wire& w, const Vec6& a);
/// Inverse of normalise().
Vec6 denormalise(const Wire& w, const Vec6& a_hat);
/// Euclidean distance of normalise(a) and normalise(b): the A-space metric (DESIGN.md §3).
double distance(const Wire& w, const Vec6& a, const Vec6& b);

/// Scale-free pose residual ‖(ω, v/L)‖ of log_se3(reference⁻¹·pose), rad-equivalent.
double pose_residual(const Wire& w, const Pose& reference, const Pose& pose);

}  // namespace ftwire::sim
