#include "ftwire/control/forward_model.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::control {

rod::ForwardOptions model_options(const Loading& load) {
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.self_intersection = false;
  if (load.active()) fo.load = rod::weight(load.line_density_kg_m, load.gravity_base);
  return fo;
}

ModelPoint evaluate_model(const rod::WireParams& p, const Loading& load, const Vec6& a, bool jacobian,
                          bool stability) {
  ModelPoint m;
  if (auto e = load.validate()) {
    m.error = *e;
    return m;
  }
  rod::ForwardOptions fo = model_options(load);
  fo.jacobian = jacobian || stability;
  fo.stability = stability;
  const rod::ForwardResult fr = rod::forward(p, a, fo);
  if (!fr.ok) {
    m.error = fr.error;
    return m;
  }
  m.tip = fr.tip;
  m.jacobian = fr.jacobian;
  m.singular = fr.singular;
  m.stable = fr.stable;
  m.conjugate_t = fr.conjugate_points.empty() ? 0.0 : fr.conjugate_points.front();
  if (!m.tip.matrix().allFinite() || ((jacobian || stability) && !m.jacobian.allFinite())) {
    m.error = "the model diverged (non-finite tip or Jacobian)";
    return m;
  }
  m.ok = true;
  return m;
}

std::optional<Vec6> model_equilibrium(const rod::WireParams& p, const Loading& load, const Pose& b,
                                      const Vec6& seed, std::string* error) {
  std::string why;
  std::optional<Vec6> a;
  if (auto e = load.validate()) {
    why = *e;
  } else {
    rod::ShootOptions so;
    so.forward = model_options(load);
    const rod::ShootResult sr = rod::shoot(p, b, seed, so);
    if (sr.converged) a = sr.a;
    why = sr.error;
  }
  if (!a && error != nullptr) *error = why.empty() ? "did not converge" : why;
  return a;
}

}  // namespace ftwire::control
