#pragma once
/// @file The analytic backend: the Kirchhoff rod forward model Φ(a) of common/rod (LieRK4,
/// model name "kirchhoff"). Output equals rod::forward(params, a, options()) exactly.
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::estimation {

class AnalyticBackend final : public ShapeBackend {
 public:
  /// Throws std::invalid_argument (one line) on invalid parameters or options.
  AnalyticBackend(const rod::WireParams& params, const ShapeOptions& options);

  [[nodiscard]] std::string model() const override { return "kirchhoff"; }
  [[nodiscard]] std::optional<std::string> set_params(const rod::WireParams& p) override;
  [[nodiscard]] const rod::WireParams& params() const override { return params_; }
  ShapeEstimate estimate(const Vec6& a) override;

  /// The rod::forward options this backend uses (for tests that recompute the same shape).
  [[nodiscard]] const rod::ForwardOptions& forward_options() const { return forward_; }

  /// rod::ForwardOptions equivalent to `o` (point Jacobians only with o.point_jacobians).
  static rod::ForwardOptions to_forward_options(const ShapeOptions& o);

 private:
  rod::WireParams params_;
  rod::ForwardOptions forward_;
};

}  // namespace ftwire::estimation
