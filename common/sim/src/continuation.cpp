/// Quasi-static continuation with snap search (method: continuation.hpp).
#include "ftwire/sim/continuation.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/stability.hpp"
#include "ftwire/sim/rng.hpp"

namespace ftwire::sim {
namespace {

/// Symmetric images of a wrench: rotation by π about x, reflections in x–y and x–z planes.
std::vector<Vec6> images(const Vec6& a) {
  std::vector<Vec6> out;
  Vec6 r = a;  // rotation by π about e1: (τ1, −τ2, −τ3, f1, −f2, −f3)
  r(1) = -r(1), r(2) = -r(2), r(4) = -r(4), r(5) = -r(5);
  out.push_back(r);
  Vec6 z = a;  // reflection z → −z: f3 → −f3; pseudo-vector τ → (−τ1, −τ2, τ3)
  z(0) = -z(0), z(1) = -z(1), z(5) = -z(5);
  out.push_back(z);
  Vec6 y = a;  // reflection y → −y: f2 → −f2; τ → (−τ1, τ2, −τ3)
  y(0) = -y(0), y(2) = -y(2), y(4) = -y(4);
  out.push_back(y);
  return out;
}

/// σ_min of Ĵ(L) below this (dimensionless) marks a fold of the branch (see continue_homotopy).
constexpr double kFoldSingular = 1e-3;

/// Smallest singular value of a dimensionless 6×6 matrix.
double singular_ratio_min(const Mat6& A) { return Eigen::JacobiSVD<Mat6>(A).singularValues()(5); }

/// The model's energy, tip and J(L) at a (no stability test).
rod::ForwardResult evaluate(const Wire& wire, const Vec3& gravity_base, const Vec6& a, int steps) {
  rod::ForwardOptions o = wire.model_options(gravity_base, steps);
  o.stability = false;
  return rod::forward(wire.params(), a, o);
}

}  // namespace

SnapSearch find_stable_equilibrium(const Wire& wire, const Vec3& gravity_base, const Pose& b,
                                   const Vec6& a_last, const ContinuationOptions& opt, std::uint64_t seed) {
  SnapSearch out;
  SolveOptions so = opt.solve;
  so.max_evaluations = opt.snap.max_evaluations;
  std::vector<Vec6> starts;
  starts.push_back(a_last);
  for (const auto& im : images(a_last)) starts.push_back(im);
  const Equilibrium free = solve_equilibrium(wire, Vec3::Zero(), b, a_last, so);
  if (free.converged) {
    starts.push_back(free.a);
    for (const auto& im : images(free.a)) starts.push_back(im);
  }
  const Vec6 a_hat = normalise(wire, a_last);
  for (int i = 0; i < 6; ++i) {
    for (double sgn : {1.0, -1.0}) {
      Vec6 d = a_hat;
      d(i) += sgn;
      starts.push_back(denormalise(wire, d));
    }
  }
  Rng rng(seed, 0x5a4bULL);
  for (int k = 0; k < opt.snap.random_starts; ++k) {
    Vec6 d = a_hat;
    for (int i = 0; i < 6; ++i) d(i) += opt.snap.spread * rng.normal();
    starts.push_back(denormalise(wire, d));
  }
  // Energy of the state that is being left (at the new b, if it still converges there; else at
  // its own b, which differs by one small substep).
  const rod::ForwardResult last = evaluate(wire, gravity_base, a_last, so.steps);
  const double e_last = last.ok ? last.energy : std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  double best_any = std::numeric_limits<double>::infinity();
  Equilibrium any;
  for (const auto& s0 : starts) {
    const Equilibrium e = solve_equilibrium(wire, gravity_base, b, s0, so);
    if (!e.converged || !e.stable) continue;
    ++out.candidates;
    const double d = distance(wire, e.a, a_last);
    if (d < best_any) {
      best_any = d;
      any = e;
    }
    // A snap releases energy: only wells below the state being left qualify.
    if (e.energy <= e_last + 1e-9 * std::abs(e_last) && d < best) {
      best = d;
      out.best = e;
      out.found = true;
    }
  }
  if (!out.found && out.candidates > 0) {
    out.best = any;
    out.found = true;
  }
  return out;
}

ContinuationResult continue_homotopy(const Wire& wire, const Homotopy& path, const Vec6& a0,
                                     const ContinuationOptions& opt, std::uint64_t seed) {
  ContinuationResult res;
  res.a = a0;
  res.b = path.b(0.0);
  res.s = 0.0;
  {
    const rod::ForwardResult r0 =
        rod::forward(wire.params(), a0, wire.model_options(path.gravity(0.0), opt.solve.steps));
    if (!r0.ok) {
      res.error = r0.error;
      return res;
    }
    res.stable = r0.stable;
    res.energy = r0.energy;
  }
  SolveOptions corrector = opt.solve;
  corrector.max_iterations = opt.corrector_iterations;
  corrector.max_evaluations = opt.corrector_evaluations;
  const int n = std::max(1, path.nominal_substeps);
  const double ds_nominal = 1.0 / n;
  const double ds_min = ds_nominal / std::pow(2.0, opt.max_halvings);
  double s = 0.0;
  double ds = ds_nominal;
  Vec6 a = a0;
  std::uint64_t snap_count = 0;
  while (s < 1.0 - 1e-12) {
    const double s1 = std::min(1.0, s + ds);
    const Pose b1 = path.b(s1);
    const Vec3 g1 = path.gravity(s1);
    // Predictor: one linearised step on the previous equilibrium (with the new gravity).
    const rod::ForwardResult prev = evaluate(wire, g1, a, opt.solve.steps);
    Vec6 pred = normalise(wire, a);
    if (prev.ok) {
      Vec6 r = geometry::log_se3(b1.inverse() * prev.tip);
      r.tail<3>() /= wire.L;
      const Vec6 step =
          -Eigen::PartialPivLU<Mat6>(rod::dimensionless_jacobian(wire.params(), prev.jacobian)).solve(r);
      if (step.allFinite() && step.norm() < opt.solve.max_step) pred += step;
    }
    Equilibrium e = solve_equilibrium(wire, g1, b1, denormalise(wire, pred), corrector);
    const Vec6 a_hat = normalise(wire, a);
    const Vec6 e_hat = normalise(wire, e.a);
    const double moved = (e_hat - a_hat).norm();
    const double corrected = (e_hat - pred).norm();
    const bool continuous = moved <= opt.jump_tolerance || corrected <= 0.3 * (pred - a_hat).norm();
    if (e.converged && e.stable && continuous) {
      s = s1;
      a = e.a;
      res.path.push_back({s, b1, a, true, false, e.energy});
      res.energy = e.energy;
      ds = std::min(ds_nominal, ds * 2.0);
      continue;
    }
    if (ds > ds_min * 1.5) {
      ds *= 0.5;
      continue;
    }
    if (!e.converged) {
      // The corrector's small budget ran out: retry with the full solver budget from the last
      // equilibrium before calling anything a snap.
      e = solve_equilibrium(wire, g1, b1, a, opt.solve);
      const double moved_full = (normalise(wire, e.a) - a_hat).norm();
      if (e.converged && e.stable && moved_full <= opt.jump_tolerance) {
        s = s1;
        a = e.a;
        res.path.push_back({s, b1, a, true, false, e.energy});
        res.energy = e.energy;
        continue;
      }
      // No solution near a well-conditioned equilibrium is a solver failure; near a singular
      // J(L) (the branch folds: σ_min of the dimensionless Ĵ(L) below kFoldSingular) it is the
      // end of the branch, and the wire snaps.
      rod::ForwardOptions fo = wire.model_options(g1, opt.solve.steps);
      fo.stability = false;
      const rod::ForwardResult last = rod::forward(wire.params(), a, fo);
      const bool fold = last.ok && singular_ratio_min(rod::dimensionless_jacobian(
                                       wire.params(), last.jacobian)) < kFoldSingular;
      if (!e.converged && !fold) {
        // A solver failure is not a physical snap: report it as what it is.
        res.error = "equilibrium solver failed at s = " + std::to_string(s1) + ": " + e.error;
        res.solver_failed = true;
        res.s = s;
        res.a = a;
        res.b = path.b(s);
        res.stable = true;
        return res;
      }
    }
    // The branch ended here: snap.
    Snap snap;
    snap.s = s1;
    snap.b = b1;
    snap.a_before = a;
    snap.reason = (e.converged && !e.stable) ? "stability lost" : "fold";
    const SnapSearch found = find_stable_equilibrium(wire, g1, b1, a, opt, seed + 7919 * (++snap_count));
    snap.candidates = found.candidates;
    if (!found.found) {
      res.error = "no stable equilibrium at s = " + std::to_string(s1) + " (" + snap.reason + ")";
      res.s = s;
      res.a = a;
      res.b = path.b(s);
      res.stable = true;
      return res;
    }
    snap.a_after = found.best.a;
    res.snaps.push_back(snap);
    s = s1;
    a = found.best.a;
    res.path.push_back({s, b1, a, true, true, found.best.energy});
    res.energy = found.best.energy;
    ds = ds_nominal;
  }
  res.ok = true;
  res.s = 1.0;
  res.a = a;
  res.b = path.b(1.0);
  res.stable = true;
  return res;
}

ContinuationResult continue_motion(const Wire& wire, const Vec3& gravity_base, const Vec6& a0, const Pose& b0,
                                   const Pose& b1, const ContinuationOptions& opt, std::uint64_t seed) {
  const Vec6 xi = geometry::log_se3(b0.inverse() * b1);
  const double rot = xi.head<3>().norm() / opt.max_rotation;
  const double tr = xi.tail<3>().norm() / (opt.max_translation * wire.L);
  Homotopy h;
  h.b = [b0, xi](double s) { return Pose(b0 * geometry::exp_se3(s * xi)); };
  h.gravity = [gravity_base](double) { return gravity_base; };
  h.nominal_substeps = std::max(1, static_cast<int>(std::ceil(std::max(rot, tr))));
  ContinuationResult r = continue_homotopy(wire, h, a0, opt, seed);
  if (r.ok) r.b = b1;
  return r;
}

}  // namespace ftwire::sim
