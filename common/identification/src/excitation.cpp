#include "ftwire/identification/excitation.hpp"

#include <Eigen/LU>
#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/rng.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::identification {
namespace {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

rod::ForwardOptions model_options(bool stability) {
  rod::ForwardOptions o;
  o.points = 2;
  o.jacobian = true;
  o.stability = stability;
  o.self_intersection = false;
  return o;
}

/// A vector uniformly distributed in the ball of radius r (rejection sampling, deterministic).
Vec3 in_ball(Rng& rng, double r) {
  for (;;) {
    const Vec3 v(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
    if (v.squaredNorm() <= 1.0) return r * v;
  }
}

/// Pose error of `model` against `target`: max(|ω| rad, |v|/L), from log(model⁻¹ target).
double pose_error(const Pose& model, const Pose& target, double L) {
  const Vec6 xi = geometry::log_se3(model.inverse() * target);
  return std::max(xi.head<3>().norm(), xi.tail<3>().norm() / L);
}

bool within_limits(const Pose& b, const Pose& b0, const ExcitationOptions& opt) {
  const Vec3 p = b.translation();
  if ((p - b0.translation()).norm() > opt.max_translation_m) return false;
  if (geometry::log_so3(b0.linear().transpose() * b.linear()).norm() > opt.max_rotation_rad) return false;
  if (p.norm() < opt.min_base_distance_m) return false;
  for (int i = 0; i < 3; ++i) {
    if (opt.box_min(i) < opt.box_max(i) && (p(i) < opt.box_min(i) || p(i) > opt.box_max(i))) return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> ExcitationOptions::validate() const {
  if (poses < 1) return "poses must be >= 1";
  if (!(step_translation_m >= 0.0) || !(step_rotation_rad >= 0.0) || !std::isfinite(step_translation_m) ||
      !std::isfinite(step_rotation_rad))
    return "step sizes must be finite and >= 0";
  if (step_translation_m == 0.0 && step_rotation_rad == 0.0) return "step sizes must not both be 0";
  if (!(max_translation_m > 0.0) || !(max_rotation_rad > 0.0)) return "workspace limits must be > 0";
  if (!(min_base_distance_m >= 0.0)) return "min_base_distance_m must be >= 0";
  if (!(max_state_step > 0.0)) return "max_state_step must be > 0";
  if (newton_iterations < 0) return "newton_iterations must be >= 0";
  if (!(max_prediction_error > 0.0)) return "max_prediction_error must be > 0";
  if (attempts_per_pose < 1) return "attempts_per_pose must be >= 1";
  if (!box_min.allFinite() || !box_max.allFinite()) return "box limits must be finite";
  return std::nullopt;
}

bool predict_stable(const rod::WireParams& nominal, const Vec6& a_from, const Pose& b_target,
                    const ExcitationOptions& opt, Vec6& a_out) {
  const rod::ForwardResult start = rod::forward(nominal, a_from, model_options(false));
  if (!start.ok) return false;
  // Linear prediction a' = a + J⁻¹δb with δb = log(Γ(a)⁻¹ b'), then Newton corrections.
  Vec6 a = a_from;
  rod::ForwardResult at = start;
  for (int k = 0; k <= opt.newton_iterations; ++k) {
    const Eigen::FullPivLU<geometry::Mat6> lu(at.jacobian);
    if (!lu.isInvertible()) return false;
    const Vec6 db = geometry::log_se3(at.tip.inverse() * b_target);
    a += lu.solve(db);
    if (!a.allFinite()) return false;
    at = rod::forward(nominal, a, model_options(false));
    if (!at.ok) return false;
  }
  if (pose_error(at.tip, b_target, nominal.L) > opt.max_prediction_error) return false;
  if (rod::distance(nominal, a_from, a) > opt.max_state_step) return false;
  if (rod::is_singular(nominal, a)) return false;
  const rod::ForwardResult end = rod::forward(nominal, a, model_options(true));
  if (!end.ok || !end.stable) return false;
  const rod::ForwardResult mid = rod::forward(nominal, 0.5 * (a_from + a), model_options(true));
  if (!mid.ok || !mid.stable) return false;
  a_out = a;
  return true;
}

ExcitationPlan plan_excitation(const rod::WireParams& nominal, const Vec6& a0, const Pose& b0,
                               const ExcitationOptions& opt) {
  ExcitationPlan plan;
  if (auto e = opt.validate()) {
    plan.error = "excitation options: " + *e;
    return plan;
  }
  if (auto e = nominal.validate()) {
    plan.error = "nominal parameters: " + *e;
    return plan;
  }
  if (!a0.allFinite()) {
    plan.error = "current wire state is not finite";
    return plan;
  }
  const rod::ForwardResult start = rod::forward(nominal, a0, model_options(true));
  if (!start.ok) {
    plan.error = "model fails at the current wire state: " + start.error;
    return plan;
  }
  if (!start.stable || rod::is_singular(nominal, a0)) {
    plan.error = "the current configuration is not stable (or singular) under the nominal parameters";
    return plan;
  }
  // The measured b0 and the nominal model's Γ(a0) differ when the nominal parameters are off;
  // steps are relative, so targets are mapped into the model's frame by the same offset:
  // b_model = Γ(a0)·b0⁻¹·b.
  const Pose offset = start.tip * b0.inverse();
  Rng rng(opt.seed);
  Vec6 a = a0;
  Pose b = b0;
  for (int i = 0; i < opt.poses; ++i) {
    bool found = false;
    for (int attempt = 0; attempt < opt.attempts_per_pose && !found; ++attempt) {
      Vec6 xi;
      xi.head<3>() = in_ball(rng, opt.step_rotation_rad);
      xi.tail<3>() = in_ball(rng, opt.step_translation_m);
      const Pose target = b * geometry::exp_se3(xi);
      if (!within_limits(target, b0, opt)) continue;
      Vec6 a_next;
      if (!predict_stable(nominal, a, offset * target, opt, a_next)) continue;
      plan.poses.push_back({target, a_next});
      a = a_next;
      b = target;
      found = true;
    }
    if (!found) {
      plan.error = "no stable pose within the limits found for step " + std::to_string(i + 1) + " after " +
                   std::to_string(opt.attempts_per_pose) + " attempts";
      plan.poses.clear();
      return plan;
    }
  }
  plan.ok = true;
  return plan;
}

}  // namespace ftwire::identification
