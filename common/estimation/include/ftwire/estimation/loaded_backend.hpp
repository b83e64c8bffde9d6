#pragma once
/// @file The loaded backend: the Kirchhoff rod under its own weight (rod::forward with
/// ForwardOptions::load = ρA·g; model name "kirchhoff-loaded"). The weight w = ρA·g acts along
/// the wire, so the shape for a base wrench a depends on the direction of gravity in the base
/// wire frame, which follows the base gripper's orientation: set_gravity_base() before each
/// estimate when the base turns. ρA = 0 or g = 0 is exactly the gravity-free model (the same
/// rod::forward, sixth-order step).
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/rod/forward.hpp"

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

  /// Replaces g in the base wire frame (m/s²), e.g. rod::gravity_in_base(base_in_world, g_world).
  /// Returns a one-line error and keeps the previous value if `g` is not finite.
  [[nodiscard]] std::optional<std::string> set_gravity_base(const Vec3& g);
  [[nodiscard]] const Vec3& gravity_base() const { return gravity_base_; }
  [[nodiscard]] double line_density() const { return rho_a_; }

  /// The rod::forward options used (sixth-order step, options.steps or the model's rule, the
  /// weight ρA·g_base as the load).
  [[nodiscard]] rod::ForwardOptions forward_options() const;

 private:
  rod::WireParams params_;
  ShapeOptions options_;
  double rho_a_ = 0.0;                ///< kg/m
  Vec3 gravity_base_ = Vec3::Zero();  ///< m/s², base wire frame
};

}  // namespace ftwire::estimation
