/// The simulated wire's equilibrium through the rod model's solver (equilibrium.hpp).
#include "ftwire/sim/equilibrium.hpp"

#include "ftwire/rod/shooting.hpp"

namespace ftwire::sim {

Equilibrium solve_equilibrium(const Wire& wire, const Vec3& gravity_base, const Pose& b, const Vec6& seed,
                              const SolveOptions& opt) {
  Equilibrium e;
  if (auto err = wire.validate()) {
    e.error = *err;
    return e;
  }
  rod::ShootOptions so;
  so.max_iterations = opt.max_iterations;
  so.tolerance = opt.tolerance;
  so.max_evaluations = opt.max_evaluations;
  so.forward = wire.model_options(gravity_base, opt.steps);
  const rod::ShootResult r = rod::shoot(wire.params(), b, seed, so);
  e.converged = r.converged;
  e.error = r.error;
  e.a = r.a;
  e.residual = r.residual;
  e.iterations = r.iterations;
  e.stable = r.stable;
  e.energy = r.energy;
  return e;
}

}  // namespace ftwire::sim
