#include "ftwire/rod/shooting.hpp"

#include <Eigen/LU>
#include <cmath>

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
    fo.steps = fo.integrator == Integrator::kLieRk6 ? default_steps(p, seed) : default_steps_rk4(p, seed);
  // Newton in the dimensionless wrench â (normalise()), on the scaled residual, so that the
  // step norm and the line search mean the same thing for every wire.
  Vec6 ah = normalise(p, seed);
  ForwardResult fr = forward(p, denormalise(p, ah), fo);
  if (!fr.ok) {
    res.error = fr.error;
    return res;
  }
  Vec6 e = scaled_residual(p, b, fr.tip);
  double cost = e.norm();
  // S maps δâ to δa; rows of J scaled by (1, 1/L).
  Mat6 S = Mat6::Zero();
  S.diagonal() = denormalise(p, Vec6::Ones());
  int it = 0;
  for (; it < opt.max_iterations && cost > opt.tolerance; ++it) {
    Mat6 Jh = fr.jacobian * S;
    Jh.bottomRows<3>() /= p.L;
    // d log(b⁻¹ q exp(δ)) ≈ (I + ½ ad(e)) δ to first order in e: sharper steps far from b.
    Vec6 e_unscaled = e;
    e_unscaled.tail<3>() *= p.L;
    Mat6 Dl = Mat6::Identity() + 0.5 * geometry::ad(e_unscaled);
    Dl.bottomRows<3>() /= p.L;
    Dl.rightCols<3>() *= p.L;
    const Mat6 A = Dl * Jh;
    const Eigen::PartialPivLU<Mat6> lu(A);
    Vec6 step = lu.solve(-e);
    if (!step.allFinite()) {
      res.error = "singular Jacobian during Newton iteration";
      break;
    }
    // Damping: cap the dimensionless step (a bend of ~1 rad per unit), then backtrack on ‖e‖.
    const double cap = 2.0 * std::max(1.0, ah.norm());
    if (step.norm() > cap) step *= cap / step.norm();
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      const Vec6 trial = ah + alpha * step;
      ForwardResult ft = forward(p, denormalise(p, trial), fo);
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
    }
    if (!accepted) break;
  }
  res.iterations = it;
  res.a = denormalise(p, ah);
  res.residual = cost;
  res.converged = cost <= opt.tolerance;
  if (!res.converged && res.error.empty()) res.error = "no convergence: residual " + std::to_string(cost);
  ForwardOptions so = opt.forward;
  so.points = 2;
  so.stability = true;
  const ForwardResult fs = forward(p, res.a, so);
  res.stable = fs.ok && fs.stable;
  return res;
}

}  // namespace ftwire::rod
