#include "ftwire/estimation/pose_wrench_fusion.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/stability.hpp"

namespace ftwire::estimation {
namespace {

/// One line if `m` is not finite, not symmetric or not positive definite; its inverse otherwise.
std::optional<std::string> spd_inverse(const Mat6& m, const char* name, Mat6* inverse) {
  if (!m.allFinite()) return std::string(name) + " is not finite";
  const double scale = m.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    return std::string(name) + " is not symmetric";
  const Eigen::LLT<Mat6> llt(m);
  if (llt.info() != Eigen::Success) return std::string(name) + " is not positive definite";
  *inverse = llt.solve(Mat6::Identity());
  if (!inverse->allFinite()) return std::string(name) + " is not invertible";
  return std::nullopt;
}

/// D = ∂/∂ε log(exp(−ε)·E) at ε = 0 (6×6, central differences of SE(3) algebra only): the
/// residual r = log(Γ(a)⁻¹b) moves by −D·J·δa when a moves by δa. D = I for E = I; far from it
/// (measurements that disagree) r − J·δa alone is not a descent direction.
Mat6 residual_derivative(const Pose& e) {
  constexpr double kEps = 1e-6;
  Mat6 d;
  for (int j = 0; j < 6; ++j) {
    Vec6 eps = Vec6::Zero();
    eps(j) = kEps;
    d.col(j) =
        (geometry::log_se3(geometry::exp_se3(-eps) * e) - geometry::log_se3(geometry::exp_se3(eps) * e)) /
        (2.0 * kEps);
  }
  return -d;
}

FusionResult failure(std::string why) {
  FusionResult r;
  r.error = std::move(why);
  return r;
}

}  // namespace

Mat6 pose_covariance(double sigma_rotation_rad, double sigma_translation_m) {
  Vec6 d;
  d << Eigen::Vector3d::Constant(sigma_rotation_rad * sigma_rotation_rad),
      Eigen::Vector3d::Constant(sigma_translation_m * sigma_translation_m);
  return d.asDiagonal();
}

FusionResult fuse_pose_wrench(const rod::WireParams& p, const FusionInput& in, const FusionOptions& opt) {
  if (auto e = p.validate()) return failure("wire parameters: " + *e);
  if (!in.wrench.allFinite()) return failure("measured wrench is not finite");
  if (!in.pose.matrix().allFinite()) return failure("measured pose is not finite");
  if (opt.seed && !opt.seed->allFinite()) return failure("seed is not finite");
  if (!(opt.max_iterations >= 1) || !(opt.max_step > 0.0) || !(opt.step_tolerance > 0.0))
    return failure("fusion options: max_iterations >= 1, max_step > 0 and step_tolerance > 0 needed");
  // Normalised coordinates x = S·a (rod/metric.hpp): the Hessian is O(1) for every wire.
  const Vec6 s = rod::normalise(p, Vec6::Ones());
  const Vec6 s_inv = s.cwiseInverse();
  Mat6 wrench_info;  // Σ_x⁻¹ = S⁻¹ Σ_a⁻¹ S⁻¹
  if (auto e = spd_inverse(in.wrench_cov, "wrench covariance", &wrench_info)) return failure(*e);
  wrench_info = s_inv.asDiagonal() * wrench_info * s_inv.asDiagonal();
  Mat6 pose_info;
  if (auto e = spd_inverse(in.pose_cov, "pose covariance", &pose_info)) return failure(*e);

  rod::ForwardOptions fo = opt.forward;
  fo.points = 2;
  fo.jacobian = true;
  fo.stability = false;
  fo.frames = false;
  fo.self_intersection = false;
  fo.point_jacobians = false;
  // One grid for every evaluation: the default rule changes the step count with a, and a cost
  // that jumps between grids stops the line search short of the minimum.
  if (fo.steps <= 0) fo.steps = rod::default_steps(p, opt.seed ? *opt.seed : in.wrench, fo.load);

  const Vec6 x_meas = s.cwiseProduct(in.wrench);
  FusionResult r;
  struct Eval {
    bool ok = false;
    std::string error;
    double cost = 0.0;
    Vec6 residual = Vec6::Zero();
    Mat6 jn = Mat6::Zero();  ///< −∂r/∂x = D·J·S⁻¹
  };
  const auto evaluate = [&](const Vec6& x) {
    Eval ev;
    ++r.evaluations;
    const auto f = rod::forward(p, s_inv.cwiseProduct(x), fo);
    if (!f.ok) {
      ev.error = f.error;
      return ev;
    }
    const Pose e = f.tip.inverse() * in.pose;
    ev.residual = geometry::log_se3(e);
    ev.jn = residual_derivative(e) * f.jacobian * s_inv.asDiagonal();
    const Vec6 dx = x - x_meas;
    ev.cost = dx.dot(wrench_info * dx) + ev.residual.dot(pose_info * ev.residual);
    ev.ok = ev.residual.allFinite() && ev.jn.allFinite() && std::isfinite(ev.cost);
    if (!ev.ok) ev.error = "model gave a non-finite tip pose or Jacobian";
    return ev;
  };

  Vec6 x = opt.seed ? Vec6(s.cwiseProduct(*opt.seed)) : x_meas;
  Eval cur = evaluate(x);
  if (!cur.ok && opt.seed) {  // a stale warm start: start from the measurement
    x = x_meas;
    cur = evaluate(x);
  }
  if (!cur.ok) return failure("model at the measured wrench: " + cur.error);
  Mat6 hessian = Mat6::Identity();
  for (int it = 0; it < opt.max_iterations; ++it) {
    r.iterations = it + 1;
    hessian = wrench_info + cur.jn.transpose() * pose_info * cur.jn;
    const Vec6 gradient = wrench_info * (x_meas - x) + cur.jn.transpose() * pose_info * cur.residual;
    Vec6 step = hessian.ldlt().solve(gradient);
    if (!step.allFinite()) return failure("Gauss-Newton step is not finite (singular Hessian)");
    if (step.norm() > opt.max_step) step *= opt.max_step / step.norm();
    double taken = 0.0;  // length of the accepted step, 0 if none lowered the cost
    for (int halving = 0; halving < 8; ++halving, step *= 0.5) {
      Eval next = evaluate(x + step);
      if (next.ok && next.cost <= cur.cost) {
        x += step;
        cur = std::move(next);
        taken = step.norm();
        break;
      }
    }
    if (taken < opt.step_tolerance) break;
  }
  hessian = wrench_info + cur.jn.transpose() * pose_info * cur.jn;
  const Mat6 cov_x = hessian.ldlt().solve(Mat6::Identity());
  r.ok = true;
  r.a = s_inv.cwiseProduct(x);
  r.covariance = s_inv.asDiagonal() * cov_x * s_inv.asDiagonal();
  r.chi2 = cur.cost;
  r.consistent = cur.cost <= opt.chi2_threshold;
  r.pose_residual = cur.residual;
  r.wrench_residual = (x - x_meas).norm();
  r.resolution = std::sqrt(std::max(0.0, cov_x.trace()));
  return r;
}

}  // namespace ftwire::estimation
