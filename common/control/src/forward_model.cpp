#include "ftwire/control/forward_model.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shooting.hpp"
#include "ftwire/rod/stability.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "ftwire/sim/loaded_rod.hpp"
#include "ftwire/sim/wire_from_params.hpp"

namespace ftwire::control {

ModelPoint evaluate_model(const rod::WireParams& p, const Loading& load, const Vec6& a, bool jacobian,
                          bool stability) {
  ModelPoint m;
  if (auto e = load.validate()) {
    m.error = *e;
    return m;
  }
  if (!load.active()) {
    rod::ForwardOptions fo;
    fo.points = 2;
    fo.jacobian = jacobian || stability;
    fo.stability = stability;
    fo.self_intersection = false;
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
  } else {
    if (auto e = p.validate()) {
      m.error = *e;
      return m;
    }
    if (!a.allFinite()) {
      m.error = "wire state is not finite";
      return m;
    }
    sim::RodOptions o;
    o.steps = std::max(o.steps, rod::default_steps_rk4(p, a));
    o.points = 0;
    o.jacobian = jacobian || stability;
    o.stability = stability;
    const sim::RodResult r =
        sim::integrate_rod(sim::wire_from_params(p, load.line_density_kg_m), load.gravity_base, a, o);
    if (!r.ok) {
      m.error = r.error;
      return m;
    }
    m.tip = r.tip;
    m.jacobian = r.jacobian;
    m.stable = r.stability.stable;
    m.conjugate_t = r.stability.conjugate_t;
  }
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
  } else if (!load.active()) {
    const rod::ShootResult sr = rod::shoot(p, b, seed);
    if (sr.converged) a = sr.a;
    why = sr.error;
  } else {
    const sim::Equilibrium eq =
        sim::solve_equilibrium(sim::wire_from_params(p, load.line_density_kg_m), load.gravity_base, b, seed);
    if (eq.converged) a = eq.a;
    why = eq.error;
  }
  if (!a && error != nullptr) *error = why.empty() ? "did not converge" : why;
  return a;
}

}  // namespace ftwire::control
