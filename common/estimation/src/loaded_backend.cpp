#include "ftwire/estimation/loaded_backend.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/rod/load.hpp"

namespace ftwire::estimation {

LoadedBackend::LoadedBackend(const rod::WireParams& params, const ShapeOptions& options)
    : params_(params),
      options_(options),
      rho_a_(options.line_density_kg_m),
      gravity_base_(options.gravity_base) {
  if (auto e = options.validate()) throw std::invalid_argument("shape options: " + *e);
  if (auto e = params.validate()) throw std::invalid_argument("wire params: " + *e);
  if (!(rho_a_ >= 0.0) || !std::isfinite(rho_a_))
    throw std::invalid_argument("shape options: line_density must be >= 0 and finite (kg/m)");
}

std::optional<std::string> LoadedBackend::set_params(const rod::WireParams& p) {
  if (auto e = p.validate()) return "wire params: " + *e;
  params_ = p;
  return std::nullopt;
}

std::optional<std::string> LoadedBackend::set_gravity_base(const Vec3& g) {
  if (!g.allFinite()) return std::string("gravity_base must be finite (m/s²)");
  gravity_base_ = g;
  return std::nullopt;
}

rod::ForwardOptions LoadedBackend::forward_options() const {
  rod::ForwardOptions o = AnalyticBackend::to_forward_options(options_);
  o.integrator = rod::Integrator::kLieRk6;  // the loaded step is sixth order
  o.load = rod::weight(rho_a_, gravity_base_);
  return o;
}

ShapeEstimate LoadedBackend::estimate(const Vec6& a) {
  ShapeEstimate out;
  if (!a.allFinite()) {
    out.error = "wire state is not finite";
    return out;
  }
  rod::ForwardResult r = rod::forward(params_, a, forward_options());
  if (!r.ok) {
    out.error = r.error;
    return out;
  }
  if (!r.tip.matrix().allFinite()) {
    out.error = "loaded rod integration diverged (non-finite tip)";
    return out;
  }
  out.ok = true;
  out.points = std::move(r.points);
  out.frames = std::move(r.frames);
  out.tip = r.tip;
  out.stable = options_.stability && r.stable;
  out.singular = r.singular;
  out.point_jacobians = std::move(r.point_jacobians);
  return out;
}

}  // namespace ftwire::estimation
