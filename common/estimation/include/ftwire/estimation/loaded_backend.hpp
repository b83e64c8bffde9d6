#pragma once
/// @file The loaded backend: the gravity-loaded Kirchhoff rod of the simulator
/// (sim::integrate_rod, sim/loaded_rod.hpp; model name "kirchhoff-loaded"). The wire's own weight
/// w = ρA·g acts along it, so the shape for a base wrench a depends on the direction of gravity in
/// the base wire frame, which follows the base gripper's orientation: set_gravity_base() before
/// each estimate when the base turns. ρA = 0 or g = 0 is the gravity-free model of
/// AnalyticBackend (same equations, a different fixed-step RK4: the two agree to integration
/// error, see tests/unit/estimation).
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/sim/loaded_rod.hpp"

namespace ftwire::estimation {

class LoadedBackend final : public ShapeBackend {
 public:
  /// Uses options.line_density_kg_m (ρA, kg/m) and options.gravity_base (m/s², base wire frame).
  /// Throws std::invalid_argument (one line) on invalid parameters or options.
  LoadedBackend(const rod::WireParams& params, const ShapeOptions& options);

  [[nodiscard]] std::string model() const override { return "kirchhoff-loaded"; }
  [[nodiscard]] std::optional<std::string> set_params(const rod::WireParams& p) override;
  [[nodiscard]] const rod::WireParams& params() const override { return params_; }
  /// Shape for base wrench a (N·m, N, base wire frame) under the current gravity. `singular` is
  /// rod::is_singular(a) when the weight is zero (a straight wire), false otherwise.
  ShapeEstimate estimate(const Vec6& a) override;

  /// Replaces g in the base wire frame (m/s²), e.g. sim::gravity_in_base(base_in_world, g_world).
  /// Returns a one-line error and keeps the previous value if `g` is not finite.
  [[nodiscard]] std::optional<std::string> set_gravity_base(const Vec3& g);
  [[nodiscard]] const Vec3& gravity_base() const { return gravity_base_; }
  [[nodiscard]] double line_density() const { return rho_a_; }

  /// The sim::RodOptions used for wrench a (steps: options.steps, or 0 = the larger of the
  /// simulator's 200 and rod::default_steps_rk4(p, a)).
  [[nodiscard]] sim::RodOptions rod_options(const Vec6& a) const;

 private:
  rod::WireParams params_;
  ShapeOptions options_;
  double rho_a_ = 0.0;                ///< kg/m
  Vec3 gravity_base_ = Vec3::Zero();  ///< m/s², base wire frame
};

}  // namespace ftwire::estimation
