#include "ftwire/identification/model.hpp"

#include <cmath>

#include "ftwire/rod/load.hpp"

namespace ftwire::identification {

std::optional<std::string> GravityModel::validate() const {
  if (!enabled) return std::nullopt;
  if (!(line_density_kg_m > 0.0) || !std::isfinite(line_density_kg_m))
    return "cost.gravity.line_density_kg_m must be > 0 (kg/m) when gravity is enabled";
  if (!gravity_base.allFinite()) return "cost.gravity.gravity_base must be finite (m/s²)";
  if (steps < 8 || steps > 100000) return "cost.gravity.steps must be in [8, 100000]";
  return std::nullopt;
}

bool evaluate_model(const rod::WireParams& p, const CostOptions& opt, const Vec6& a, bool jacobian,
                    const std::optional<Vec3>& gravity_base, ModelPoint& out) {
  rod::ForwardOptions fo = model_options(opt, jacobian);
  if (opt.gravity.enabled) {
    fo.integrator = rod::Integrator::kLieRk6;
    fo.steps = opt.gravity.steps;
    fo.load = rod::weight(opt.gravity.line_density_kg_m, gravity_base.value_or(opt.gravity.gravity_base));
  }
  const rod::ForwardResult f = rod::forward(p, a, fo);
  if (!f.ok || !f.tip.matrix().allFinite()) return false;
  out.tip = f.tip;
  if (jacobian) {
    if (!f.jacobian.allFinite()) return false;
    out.jacobian = f.jacobian;
  }
  return true;
}

}  // namespace ftwire::identification
