#pragma once
/// @file Gravity-aware identification model: the wire's own weight in the forward model.
///
/// The gravity-free Kirchhoff model (common/rod) cannot explain the sag of a wire under its own
/// weight: Nitinol 2 mm, 0.82 m, held horizontally moves by ~40 mm, which an estimator on the
/// gravity-free model absorbs into a biased c and L. With the weight per length w = ρA·g known
/// (ρA a material property, g the gravity in the **base wire frame**, i.e. R_world_baseᵀ·g_world
/// from the base gripper's orientation), the costs evaluate Γ_η and J_η on the gravity-loaded
/// rod of common/sim (loaded_rod.hpp: f' = −u×f − Rᵀw, M' = F M − K J; derivation and
/// finite-difference tests there). ρA is not identified: it is known to far better than the
/// stiffness (density × cross-section) and would be nearly collinear with c/L³.
#include <optional>
#include <string>

#include "ftwire/geometry/types.hpp"

namespace ftwire::identification {

/// Standard gravity, m/s².
inline constexpr double kStandardGravity = 9.80665;

/// Configuration of the gravity-aware model (EstimatorConfig::cost.gravity). Off by default: the
/// gravity-free model of common/rod, exactly as before.
struct GravityModel {
  /// Use the gravity-loaded rod model (needs line_density_kg_m > 0).
  bool enabled = false;
  /// Mass per unit length ρA of the wire, kg/m (e.g. Nitinol 2 mm: 0.02026, 3 mm: 0.04559).
  double line_density_kg_m = 0.0;
  /// Gravity in the base wire frame, m/s², for samples that do not carry their own
  /// (Sample::gravity_base). Default: base wire frame level with the world, z up.
  geometry::Vec3 gravity_base{0.0, 0.0, -kStandardGravity};
  /// Fixed step count of the loaded model (sixth-order step, rod/integrator.hpp) per evaluation,
  /// fixed so the cost is smooth in η. 24 sixth-order steps cost about what 50 RK4 steps did and
  /// are more accurate (error ∝ h⁶ against h⁴).
  int steps = 24;

  /// Error message for the first invalid field, nothing if valid (checked only when enabled).
  [[nodiscard]] std::optional<std::string> validate() const;
};

}  // namespace ftwire::identification
