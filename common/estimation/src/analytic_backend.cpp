#include "ftwire/estimation/analytic_backend.hpp"

#include <stdexcept>

namespace ftwire::estimation {

rod::ForwardOptions AnalyticBackend::to_forward_options(const ShapeOptions& o) {
  rod::ForwardOptions f;
  f.points = o.points;
  f.stability = o.stability;
  f.jacobian = o.stability || o.point_jacobians;  // the stability test needs J; a plain shape does not
  f.frames = o.frames;
  f.self_intersection = o.self_intersection;
  f.point_jacobians = o.point_jacobians;
  f.integrator = rod::Integrator::kLieRk4;
  f.steps = o.steps;
  return f;
}

AnalyticBackend::AnalyticBackend(const rod::WireParams& params, const ShapeOptions& options)
    : params_(params), forward_(to_forward_options(options)) {
  if (auto e = options.validate()) throw std::invalid_argument("shape options: " + *e);
  if (auto e = params.validate()) throw std::invalid_argument("wire params: " + *e);
}

std::optional<std::string> AnalyticBackend::set_params(const rod::WireParams& p) {
  if (auto e = p.validate()) return "wire params: " + *e;
  params_ = p;
  return std::nullopt;
}

ShapeEstimate AnalyticBackend::estimate(const Vec6& a) {
  ShapeEstimate out;
  if (!a.allFinite()) {
    out.error = "wire state is not finite";
    return out;
  }
  rod::ForwardResult r = rod::forward(params_, a, forward_);
  if (!r.ok) {
    out.error = r.error;
    return out;
  }
  out.ok = true;
  out.points = std::move(r.points);
  out.frames = std::move(r.frames);
  out.tip = r.tip;
  out.stable = r.stable;
  out.singular = r.singular;
  out.point_jacobians = std::move(r.point_jacobians);
  return out;
}

}  // namespace ftwire::estimation
