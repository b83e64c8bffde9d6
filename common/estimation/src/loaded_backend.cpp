#include "ftwire/estimation/loaded_backend.hpp"

#include <algorithm>
#include <stdexcept>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/stability.hpp"
#include "ftwire/sim/wire_from_params.hpp"

namespace ftwire::estimation {

LoadedBackend::LoadedBackend(const rod::WireParams& params, const ShapeOptions& options)
    : params_(params),
      options_(options),
      rho_a_(options.line_density_kg_m),
      gravity_base_(options.gravity_base) {
  if (auto e = options.validate()) throw std::invalid_argument("shape options: " + *e);
  if (auto e = params.validate()) throw std::invalid_argument("wire params: " + *e);
  if (auto e = sim::wire_from_params(params, rho_a_).validate()) throw std::invalid_argument(*e);
}

std::optional<std::string> LoadedBackend::set_params(const rod::WireParams& p) {
  if (auto e = p.validate()) return "wire params: " + *e;
  if (auto e = sim::wire_from_params(p, rho_a_).validate()) return *e;
  params_ = p;
  return std::nullopt;
}

std::optional<std::string> LoadedBackend::set_gravity_base(const Vec3& g) {
  if (!g.allFinite()) return std::string("gravity_base must be finite (m/s²)");
  gravity_base_ = g;
  return std::nullopt;
}

sim::RodOptions LoadedBackend::rod_options(const Vec6& a) const {
  sim::RodOptions o;
  o.steps = options_.steps > 0 ? options_.steps : std::max(o.steps, rod::default_steps_rk4(params_, a));
  o.points = options_.points;
  o.stability = options_.stability;
  o.jacobian = options_.stability;  // the stability test needs J; a plain shape does not
  o.frames = options_.frames;
  return o;
}

ShapeEstimate LoadedBackend::estimate(const Vec6& a) {
  ShapeEstimate out;
  if (!a.allFinite()) {
    out.error = "wire state is not finite";
    return out;
  }
  sim::RodResult r =
      sim::integrate_rod(sim::wire_from_params(params_, rho_a_), gravity_base_, a, rod_options(a));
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
  out.stable = options_.stability && r.stability.stable;
  const bool weightless = rho_a_ == 0.0 || gravity_base_.squaredNorm() == 0.0;
  out.singular = weightless && rod::is_singular(params_, a);
  return out;
}

}  // namespace ftwire::estimation
