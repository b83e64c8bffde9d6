#pragma once
/// @file Gravity-aware model wrench for the calibration procedure: the base wrench a (N·m, N,
/// base wire frame) whose GRAVITY-LOADED Kirchhoff rod (rod::forward with the weight as load)
/// best explains a marker set, i.e. a minimising
///     C(a) = Σ_k ‖p_k − x_k(a)‖²,
/// p_k the markers (base wire frame, m), x_k(a) the closest point to p_k of the loaded centreline
/// polyline (`points` nodes, t_j = j·L/(points − 1)), with the closest-point rule of
/// rod::fit_shape (ordered markers: the foot of marker k is searched from the segment of the
/// foot of marker k − 1 on). The gravity-free rod::fit_shape (which learns the weight's effect as
/// a wrench) seeds a Levenberg–Marquardt on â = (τ L / c2, f L² / c2) with a forward-difference
/// Jacobian of the stacked residual p_k − x_k (6 parameters: 7 rod integrations per iteration).
///
/// Header-only: include it only from a target linking ftwire::rod (interface target
/// ftwire::sensing_rod), so that ftwire::sensing itself does not depend on the rod model.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/rod/closest_point.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/stability.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"

namespace ftwire::sensing {

struct LoadedFitOptions {
  bool ordered = false;           ///< markers given in order along the wire (base first)
  int points = 81;                ///< loaded-rod centreline nodes used for the closest points
  int steps = 0;                  ///< model steps; 0 = rod::default_steps(seed, load), fixed per fit
  int max_iterations = 60;        ///< Levenberg–Marquardt iterations
  double fd_step_hat = 1e-6;      ///< forward-difference step in â (dimensionless)
  double step_tolerance = 1e-10;  ///< stop when ‖δâ‖ falls below this (dimensionless)
  rod::FitOptions seed_fit;       ///< options of the gravity-free seed fit (its seed is replaced)
};

struct LoadedFitResult {
  bool ok = false;
  std::string error;              ///< one line when !ok
  Vec6 a = Vec6::Zero();          ///< loaded-model wrench, N·m and N, base wire frame
  double rms = 0.0;               ///< RMS marker-to-loaded-wire distance at a, m
  int iterations = 0;             ///< LM iterations
  Vec6 seed_a = Vec6::Zero();     ///< gravity-free fit (the LM's start), N·m and N
  double seed_rms = 0.0;          ///< its RMS against the LOADED model, m
  double gravity_free_rms = 0.0;  ///< the gravity-free fit's own (gravity-free model) RMS, m
};

namespace detail {

/// Stacked residuals p_k − x_k(a) (3 per marker, m) on the loaded polyline; false if the rod
/// integration failed or is not finite.
inline bool loaded_residuals(const rod::WireParams& params, const Vec6& a, const std::vector<Vec3>& markers,
                             bool ordered, const rod::ForwardOptions& ro, Eigen::VectorXd& r) {
  const rod::ForwardResult rr = rod::forward(params, a, ro);
  if (!rr.ok || rr.points.size() < 2) return false;
  r.resize(static_cast<Eigen::Index>(3 * markers.size()));
  int first = 0;
  for (std::size_t k = 0; k < markers.size(); ++k) {
    const rod::ClosestPoint cp = rod::closest_point(rr.points, markers[k], ordered ? first : 0);
    if (ordered) first = cp.segment;
    r.segment<3>(static_cast<Eigen::Index>(3 * k)) = markers[k] - cp.point;
  }
  return r.allFinite();
}

}  // namespace detail

/// Fits the loaded rod (stiffness and length of `params`, line density `rho_a` kg/m, gravity
/// `gravity_base` m/s² in the base wire frame) to `markers` (base wire frame, m, all finite,
/// at least 3). `seed`: warm start of the gravity-free seed fit (none = its global stage).
/// Never throws: bad input or a failed fit gives ok = false with a one-line error.
inline LoadedFitResult fit_loaded_shape(const rod::WireParams& params, double rho_a, const Vec3& gravity_base,
                                        const std::vector<Vec3>& markers, const std::optional<Vec6>& seed,
                                        const LoadedFitOptions& opt = {}) {
  LoadedFitResult res;
  if (auto e = params.validate()) {
    res.error = "loaded fit: wire params: " + *e;
    return res;
  }
  if (!(rho_a >= 0.0) || !std::isfinite(rho_a) || !gravity_base.allFinite()) {
    res.error = "loaded fit: rho_a must be >= 0 (kg/m) and gravity finite (m/s²)";
    return res;
  }
  if (markers.size() < 3 || opt.points < 2 || opt.max_iterations < 0 || !(opt.fd_step_hat > 0.0)) {
    res.error = "loaded fit: need >= 3 markers, points >= 2, fd_step_hat > 0";
    return res;
  }
  for (const auto& m : markers) {
    if (!m.allFinite()) {
      res.error = "loaded fit: markers must be finite";
      return res;
    }
  }
  // 1. Gravity-free seed.
  rod::FitOptions fo = opt.seed_fit;
  fo.ordered = opt.ordered;
  fo.seed = seed;
  const rod::FitResult gf = rod::fit_shape(params, markers, fo);
  Vec6 a0 = gf.ok ? gf.a : seed.value_or(Vec6::Zero());
  res.gravity_free_rms = gf.rms;

  rod::ForwardOptions ro;
  ro.points = opt.points;
  ro.jacobian = false;
  ro.stability = false;
  ro.self_intersection = false;
  ro.load = rod::weight(rho_a, gravity_base);
  ro.steps = opt.steps > 0 ? opt.steps : rod::default_steps(params, a0, ro.load);

  // 2. Levenberg–Marquardt on â.
  auto residual = [&](const Vec6& a_hat, Eigen::VectorXd& r) {
    return detail::loaded_residuals(params, rod::denormalise(params, a_hat), markers, opt.ordered, ro, r);
  };
  Vec6 x = rod::normalise(params, a0);
  Eigen::VectorXd r;
  if (!residual(x, r)) {
    // The gravity-free fit's wrench may integrate badly under load; try the caller's seed.
    x = rod::normalise(params, seed.value_or(Vec6::Zero()));
    if (!residual(x, r)) {
      res.error = "loaded fit: the loaded rod does not integrate at the seed";
      return res;
    }
  }
  res.seed_a = rod::denormalise(params, x);
  const auto n_res = static_cast<double>(markers.size());
  res.seed_rms = std::sqrt(r.squaredNorm() / n_res);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  Eigen::MatrixXd J(r.size(), 6);
  Eigen::VectorXd rp;
  Eigen::VectorXd rt;
  int it = 0;
  for (; it < opt.max_iterations; ++it) {
    bool jac_ok = true;
    for (int j = 0; j < 6 && jac_ok; ++j) {
      Vec6 xp = x;
      xp(j) += opt.fd_step_hat;
      jac_ok = residual(xp, rp);
      // r = p − x(a): ∂r/∂â = −∂x/∂â.
      if (jac_ok) J.col(j) = (rp - r) / opt.fd_step_hat;
    }
    if (!jac_ok) break;
    const Mat6 A = J.transpose() * J;
    const Vec6 b = -J.transpose() * r;
    bool improved = false;
    bool converged = false;
    double step_norm = 0.0;
    for (int tries = 0; tries < 12; ++tries) {
      Mat6 Ad = A;
      for (int i = 0; i < 6; ++i) Ad(i, i) += lambda * std::max(A(i, i), 1e-12);
      const Vec6 dx = Ad.ldlt().solve(b);
      if (!dx.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      step_norm = dx.norm();
      const Vec6 xt = x + dx;
      if (residual(xt, rt) && rt.squaredNorm() < cost) {
        // Converged when the cost no longer decreases measurably (relative 1e-12 or 1e-20 m²).
        converged = cost - rt.squaredNorm() < 1e-12 * cost + 1e-20;
        x = xt;
        r = rt;
        cost = rt.squaredNorm();
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        break;
      }
      lambda *= 10.0;
      if (step_norm < opt.step_tolerance) break;
    }
    if (!improved || converged || step_norm < opt.step_tolerance) {
      ++it;
      break;
    }
  }
  res.iterations = it;
  res.a = rod::denormalise(params, x);
  res.rms = std::sqrt(cost / n_res);
  res.ok = res.a.allFinite() && std::isfinite(res.rms);
  if (!res.ok) res.error = "loaded fit: not finite";
  return res;
}

/// Adapter for build_calibration_pairs(): the loaded fit per marker set (`seed` = the
/// procedure's warm start, handed to the gravity-free seed fit).
inline ModelWrenchFn make_loaded_model_wrench(const rod::WireParams& params, double rho_a,
                                              const Vec3& gravity_base, const LoadedFitOptions& opt = {}) {
  return
      [params, rho_a, gravity_base, opt](const std::vector<Vec3>& markers, const std::optional<Vec6>& seed) {
        const LoadedFitResult r = fit_loaded_shape(params, rho_a, gravity_base, markers, seed, opt);
        ModelFit f;
        f.ok = r.ok;
        f.error = r.error;
        f.a = r.a;
        f.rms_m = r.rms;
        return f;
      };
}

}  // namespace ftwire::sensing
