/// Damped Newton for q(L; a) = b (method: equilibrium.hpp).
#include "ftwire/sim/equilibrium.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <sstream>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sim {
namespace {

/// Scaled residual r̂ = (ω, v/L) of log(b⁻¹ q).
Vec6 residual(const Wire& w, const Pose& b, const Pose& q) {
  Vec6 r = geometry::log_se3(b.inverse() * q);
  r.tail<3>() /= w.L;
  return r;
}

/// Ĵ = diag(I, I/L) J diag(c2/L I, c2/L² I): δr̂ ≈ Ĵ δâ.
Mat6 scaled(const Wire& w, const Mat6& J) {
  Mat6 S = J;
  S.bottomRows<3>() /= w.L;
  S.leftCols<3>() *= w.c(1) / w.L;
  S.rightCols<3>() *= w.c(1) / (w.L * w.L);
  return S;
}

}  // namespace

Equilibrium solve_equilibrium(const Wire& wire, const Vec3& gravity_base, const Pose& b, const Vec6& seed,
                              const SolveOptions& opt) {
  Equilibrium e;
  if (auto err = wire.validate()) {
    e.error = *err;
    return e;
  }
  if (!b.matrix().allFinite() || !seed.allFinite()) {
    e.error = "solve_equilibrium: b and seed must be finite";
    return e;
  }
  RodOptions ro;
  ro.steps = opt.steps;
  ro.stability = false;
  ro.jacobian = true;

  Vec6 a_hat = normalise(wire, seed);
  int evaluations = 1;
  RodResult cur = integrate_rod(wire, gravity_base, seed, ro);
  if (!cur.ok) {
    e.error = cur.error;
    return e;
  }
  Vec6 r = residual(wire, b, cur.tip);
  double rn = r.norm();
  double lambda = 0.0;
  int it = 0;
  for (; it < opt.max_iterations && rn > opt.tolerance; ++it) {
    const Mat6 Jh = scaled(wire, cur.jacobian);
    bool accepted = false;
    for (int attempt = 0; attempt < 4 && !accepted && evaluations < opt.max_evaluations; ++attempt) {
      Vec6 step;
      if (lambda == 0.0) {
        Eigen::PartialPivLU<Mat6> lu(Jh);
        step = -lu.solve(r);
        if (!step.allFinite() || std::abs(lu.determinant()) < 1e-14) {
          lambda = 1e-6;
          continue;
        }
      } else {
        const Mat6 A = Jh.transpose() * Jh + lambda * Mat6::Identity();
        step = -A.ldlt().solve(Jh.transpose() * r);
      }
      const double sn = step.norm();
      if (sn > opt.max_step) step *= opt.max_step / sn;
      // Backtracking on ‖r̂‖.
      for (double alpha = 1.0; alpha >= 1.0 / 32.0 && evaluations < opt.max_evaluations; alpha *= 0.5) {
        const Vec6 trial_hat = a_hat + alpha * step;
        ++evaluations;
        RodResult trial = integrate_rod(wire, gravity_base, denormalise(wire, trial_hat), ro);
        if (!trial.ok) continue;
        const Vec6 rt = residual(wire, b, trial.tip);
        const double rtn = rt.norm();
        if (rtn < (1.0 - 1e-4 * alpha) * rn) {
          a_hat = trial_hat;
          cur = std::move(trial);
          r = rt;
          rn = rtn;
          accepted = true;
          break;
        }
      }
      if (!accepted) lambda = lambda == 0.0 ? 1e-6 : lambda * 10.0;
    }
    if (!accepted) break;
    lambda = lambda > 0.0 ? lambda * 0.1 : 0.0;
    if (lambda < 1e-9) lambda = 0.0;
  }
  e.a = denormalise(wire, a_hat);
  e.residual = rn;
  e.iterations = it;
  e.converged = rn <= opt.tolerance;
  if (!e.converged) {
    std::ostringstream os;
    os << "Newton did not converge: residual " << rn << " after " << it << " iterations";
    e.error = os.str();
    return e;
  }
  RodOptions so;
  so.steps = opt.steps;
  RodResult fin = integrate_rod(wire, gravity_base, e.a, so);
  e.stable = fin.ok && fin.stability.stable;
  e.energy = fin.energy;
  return e;
}

}  // namespace ftwire::sim
