#include "ftwire/rod/shooting.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/stability.hpp"

namespace ftwire::rod {

namespace {

/// Scaled residual e = log(b⁻¹ q(L)) with the translation divided by L (rad, 1).
Vec6 scaled_residual(const WireParams& p, const Pose& b, const Pose& q) {
  Vec6 e = geometry::log_se3(b.inverse() * q);
  e.tail<3>() /= p.L;
  return e;
}

}  // namespace

ShootResult shoot(const WireParams& p, const Pose& b, const Vec6& seed, const ShootOptions& opt) {
  ShootResult res;
  if (auto e = p.validate()) {
    res.error = *e;
    return res;
  }
  if (!seed.allFinite() || !b.matrix().allFinite()) {
    res.error = "seed and b must be finite";
    return res;
  }
  if ((b.linear().transpose() * b.linear() - Mat3::Identity()).norm() > 1e-6 ||
      b.linear().determinant() < 0.0) {
    res.error = "b must be a rigid transform (orthonormal rotation)";
    return res;
  }
  ForwardOptions fo = opt.forward;
  fo.points = 2;
  fo.jacobian = true;
  fo.stability = false;
  fo.frames = false;
  fo.point_jacobians = false;
  fo.self_intersection = false;
  // One discretisation for the whole solve (the default step count depends on the load, and a
  // jump in it between iterations would make the residual non-smooth).
  if (fo.steps == 0)
    fo.steps = fo.integrator == Integrator::kLieRk6 ? default_steps(p, seed, fo.load)
                                                    : default_steps_rk4(p, seed, fo.load);
  // Newton in the dimensionless wrench â (normalise()), on the scaled residual, so that the
  // step norm and the line search mean the same thing for every wire.
  Vec6 ah = normalise(p, seed);
  ForwardResult fr = forward(p, denormalise(p, ah), fo);
  int evaluations = 1;
  if (!fr.ok) {
    res.error = fr.error;
    return res;
  }
  Vec6 e = scaled_residual(p, b, fr.tip);
  double cost = e.norm();
  // S maps δâ to δa; rows of J scaled by (1, 1/L).
  Mat6 S = Mat6::Zero();
  S.diagonal() = denormalise(p, Vec6::Ones());
  double lambda = 0.0;  // Levenberg–Marquardt damping, 0 = plain Newton
  int it = 0;
  for (; it < opt.max_iterations && cost > opt.tolerance && evaluations < opt.max_evaluations; ++it) {
    Mat6 Jh = fr.jacobian * S;
    Jh.bottomRows<3>() /= p.L;
    // d log(b⁻¹ q exp(δ)) ≈ (I + ½ ad(e)) δ to first order in e: sharper steps far from b.
    Vec6 e_unscaled = e;
    e_unscaled.tail<3>() *= p.L;
    Mat6 Dl = Mat6::Identity() + 0.5 * geometry::ad(e_unscaled);
    Dl.bottomRows<3>() /= p.L;
    Dl.rightCols<3>() *= p.L;
    const Mat6 A = Dl * Jh;
    // Damping: cap the dimensionless step (a bend of ~1 rad per unit), then backtrack on ‖e‖.
    const double cap = 2.0 * std::max(1.0, ah.norm());
    bool accepted = false;
    for (int attempt = 0; attempt < 6 && !accepted && evaluations < opt.max_evaluations; ++attempt) {
      Vec6 step;
      if (lambda == 0.0) {
        const Eigen::PartialPivLU<Mat6> lu(A);
        step = lu.solve(-e);
        if (!step.allFinite() || !(std::abs(lu.determinant()) > 1e-14)) {
          lambda = 1e-6;
          continue;
        }
      } else {
        const Mat6 N = A.transpose() * A + lambda * Mat6::Identity();
        step = -N.ldlt().solve(A.transpose() * e);
        if (!step.allFinite()) break;
      }
      if (step.norm() > cap) step *= cap / step.norm();
      double alpha = 1.0;
      for (int ls = 0; ls < 30 && evaluations < opt.max_evaluations; ++ls) {
        const Vec6 trial = ah + alpha * step;
        ForwardResult ft = forward(p, denormalise(p, trial), fo);
        ++evaluations;
        if (ft.ok) {
          const Vec6 et = scaled_residual(p, b, ft.tip);
          const double ct = et.norm();
          if (ct < (1.0 - 1e-4 * alpha) * cost) {
            ah = trial;
            fr = std::move(ft);
            e = et;
            cost = ct;
            accepted = true;
            break;
          }
        }
        alpha *= 0.5;
        if (alpha < 1.0 / 1024.0) break;
      }
      if (!accepted) lambda = lambda == 0.0 ? 1e-6 : lambda * 10.0;
    }
    if (!accepted) break;
    lambda = lambda * 0.1 < 1e-9 ? 0.0 : lambda * 0.1;
  }
  res.iterations = it;
  res.evaluations = evaluations;
  res.a = denormalise(p, ah);
  res.residual = cost;
  res.converged = cost <= opt.tolerance;
  if (!res.converged) {
    std::ostringstream os;
    os << "no convergence: residual " << cost << " after " << it << " iterations and " << evaluations
       << " integrations";
    res.error = os.str();
  }
  ForwardOptions so = opt.forward;
  so.points = 2;
  so.stability = opt.stability;
  so.jacobian = true;
  so.self_intersection = false;
  const ForwardResult fs = forward(p, res.a, so);
  res.stable = opt.stability && fs.ok && fs.stable;
  res.energy = fs.ok ? fs.energy : fr.energy;
  return res;
}

ShootResult continue_load(const WireParams& p, const Pose& b, const Vec6& a0, const ShootOptions& opt) {
  ShootResult res;
  if (auto e = p.validate()) {
    res.error = *e;
    return res;
  }
  const Vec3 load = opt.forward.load;
  if (!load.allFinite() || !a0.allFinite()) {
    res.error = "load and a0 must be finite";
    return res;
  }
  const double gamma = load.norm() * p.L * p.L * p.L / p.c(1);
  const int n = std::max(1, static_cast<int>(std::ceil(gamma / 0.25)));
  const double ds_min = 1.0 / (n * 64.0);
  double s = 0.0;
  double ds = 1.0 / n;
  Vec6 a = a0;
  ShootOptions so = opt;
  so.stability = true;
  int total = 0;
  while (s < 1.0 - 1e-12) {
    const double s1 = std::min(1.0, s + ds);
    so.forward.load = s1 * load;
    so.forward.steps = 0;
    const ShootResult r = shoot(p, b, a, so);
    total += r.evaluations;
    if (r.converged && r.stable && (normalise(p, r.a) - normalise(p, a)).norm() <= 1.0) {
      s = s1;
      a = r.a;
      res = r;
      ds = std::min(1.0 / n, 2.0 * ds);
      continue;
    }
    if (ds > ds_min * 1.5) {
      ds *= 0.5;
      continue;
    }
    std::ostringstream os;
    os << "the branch ends at " << s * 100.0 << " % of the load ("
       << (!r.converged ? r.error
           : !r.stable  ? std::string("stability lost")
                        : std::string("jump"))
       << ")";
    res = ShootResult{};
    res.a = a;
    res.error = os.str();
    res.evaluations = total;
    return res;
  }
  res.evaluations = total;
  return res;
}

}  // namespace ftwire::rod
