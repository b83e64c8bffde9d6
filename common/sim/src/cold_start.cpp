/// Cold-start equilibrium (no seed): gravity-free multi-start, then gravity homotopy.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/continuation.hpp"
#include "ftwire/sim/rng.hpp"

namespace ftwire::sim {

namespace {

/// Multi-start + continuation along b at a fixed gravity (step 1 of solve_cold with g = 0).
Equilibrium multi_start(const Wire& wire, const Vec3& gravity_base, const Pose& b, const SolveOptions& opt,
                        std::uint64_t seed) {
  Equilibrium best;
  best.error = "no stable equilibrium found by the multi-start";
  if (auto err = wire.validate()) {
    best.error = *err;
    return best;
  }
  // Trial wrenches in â: planar arcs, S-shapes and a helix, plus random draws.
  std::vector<Vec6> trials = {
      (Vec6() << 0, 0, 2, 0, 0, 0).finished(),   (Vec6() << 0, 2, 0, 0, 0, 0).finished(),
      (Vec6() << 0, 0, -2, 0, 0, 0).finished(),  (Vec6() << 0, -2, 0, 0, 0, 0).finished(),
      (Vec6() << 0, 0, 3, 0, -6, 0).finished(),  (Vec6() << 0, 3, 0, 0, 0, 6).finished(),
      (Vec6() << 0.5, 1, 1, 0, 1, 1).finished(), (Vec6() << 0, 0, 0.3, 0, 0.3, 0.3).finished(),
  };
  Rng rng(seed, 0xc01dULL);
  for (int k = 0; k < 16; ++k) {
    Vec6 t;
    for (int i = 0; i < 6; ++i) t(i) = 3.0 * rng.normal();
    trials.push_back(t);
  }
  rod::ForwardOptions ro = wire.model_options(gravity_base, opt.steps);
  ro.jacobian = false;
  ro.stability = false;
  const rod::WireParams params = wire.params();
  std::vector<std::pair<double, Vec6>> ranked;
  for (const auto& t : trials) {
    const Vec6 a = denormalise(wire, t);
    const rod::ForwardResult r = rod::forward(params, a, ro);
    if (r.ok) ranked.emplace_back(pose_residual(wire, b, r.tip), a);
  }
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& x, const auto& y) { return x.first < y.first; });
  ContinuationOptions co;
  co.solve = opt;
  double best_energy = std::numeric_limits<double>::infinity();
  const std::size_t tries = std::min<std::size_t>(4, ranked.size());
  for (std::size_t i = 0; i < tries; ++i) {
    const Vec6 a0 = ranked[i].second;
    const rod::ForwardResult r0 = rod::forward(params, a0, wire.model_options(gravity_base, opt.steps));
    if (!r0.ok || !r0.stable) continue;
    const ContinuationResult c = continue_motion(wire, gravity_base, a0, r0.tip, b, co, seed + i);
    if (!c.ok) continue;
    // Polish at b itself.
    Equilibrium e = solve_equilibrium(wire, gravity_base, b, c.a, opt);
    if (e.converged && e.stable && e.energy < best_energy) {
      best_energy = e.energy;
      best = e;
    }
  }
  return best;
}

}  // namespace

Equilibrium solve_gravity_free(const Wire& wire, const Pose& b, const SolveOptions& opt, std::uint64_t seed) {
  return multi_start(wire, Vec3::Zero(), b, opt, seed);
}

Equilibrium add_gravity(const Wire& wire, const Vec3& gravity_base, const Pose& b, const Vec6& a0,
                        const SolveOptions& opt, std::uint64_t seed) {
  ContinuationOptions co;
  co.solve = opt;
  Homotopy h;
  h.b = [b](double) { return b; };
  h.gravity = [gravity_base](double s) { return Vec3(s * gravity_base); };
  // Substeps: the gravity number in units of 0.25 (at least 4).
  const double gamma = wire.rho_a * gravity_base.norm() * std::pow(wire.L, 3) / wire.c(1);
  h.nominal_substeps = std::max(4, static_cast<int>(std::ceil(gamma / 0.25)));
  const ContinuationResult c = continue_homotopy(wire, h, a0, co, seed);
  if (!c.ok) {
    Equilibrium e;
    e.a = c.a;
    e.error = "gravity homotopy failed: " + c.error;
    return e;
  }
  return solve_equilibrium(wire, gravity_base, b, c.a, opt);
}

Equilibrium solve_cold(const Wire& wire, const Vec3& gravity_base, const Pose& b, const SolveOptions& opt,
                       std::uint64_t seed) {
  const Equilibrium free = solve_gravity_free(wire, b, opt, seed);
  if (gravity_base.norm() == 0.0 || wire.rho_a == 0.0) return free;
  if (free.converged) {
    Equilibrium e = add_gravity(wire, gravity_base, b, free.a, opt, seed);
    if (e.converged && e.stable) return e;
  }
  return multi_start(wire, gravity_base, b, opt, seed);
}

}  // namespace ftwire::sim
