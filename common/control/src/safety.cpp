#include "ftwire/control/safety.hpp"

#include <cstdio>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/geometry/se3.hpp"

namespace ftwire::control {

const char* to_string(StopReason r) {
  switch (r) {
    case StopReason::kNone:
      return "none";
    case StopReason::kStopRequest:
      return "stop";
    case StopReason::kCollision:
      return "collision";
    case StopReason::kSnap:
      return "snap";
    case StopReason::kStale:
      return "stale";
    case StopReason::kUnstable:
      return "unstable";
    case StopReason::kWorkspace:
      return "workspace";
    case StopReason::kBudget:
      return "budget";
    case StopReason::kModel:
      return "model";
    case StopReason::kDriver:
      return "driver";
    case StopReason::kPreempted:
      return "preempted";
    case StopReason::kBadInput:
      return "bad input";
  }
  return "?";
}

std::string Verdict::text() const {
  if (ok()) return {};
  return detail.empty() ? std::string(to_string(reason)) : std::string(to_string(reason)) + ": " + detail;
}

Verdict check_workspace(const WorkspaceBox& box, const Pose& target) {
  if (!target.matrix().allFinite()) return {StopReason::kWorkspace, "target pose is not finite"};
  if (!box.enabled) return {};
  const Vec3 p = target.translation();
  static const char* const kAxis[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (p(i) < box.min(i) || p(i) > box.max(i)) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "target %s = %.4f m outside [%.4f, %.4f] m (base wire frame)", kAxis[i],
                    p(i), box.min(i), box.max(i));
      return {StopReason::kWorkspace, buf};
    }
  }
  return {};
}

Verdict check_reach(double reach_m, const Pose& target) {
  if (!target.matrix().allFinite()) return {StopReason::kWorkspace, "target pose is not finite"};
  const double d = target.translation().norm();
  if (d <= reach_m) return {};
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "beyond reach: target %.4f m from the base, the wire allows %.4f m (max_reach)", d, reach_m);
  return {StopReason::kWorkspace, buf};
}

Verdict check_predicted_stability(const rod::WireParams& p, const Step& step, Prediction how,
                                  const Loading& load, bool recover) {
  Vec6 a = step.predicted_a;
  if (how == Prediction::kShoot) {
    const Pose target = step.model_pose * geometry::exp_se3(step.twist);
    std::string why;
    const auto eq = model_equilibrium(p, load, target, step.predicted_a, &why);
    if (!eq) return {StopReason::kUnstable, "no model equilibrium at the step's target (" + why + ")"};
    a = *eq;
  }
  const ModelPoint fr = evaluate_model(p, load, a, true, true);
  if (!fr.ok) return {StopReason::kUnstable, "model fails at the predicted state: " + fr.error};
  if (fr.singular) return {StopReason::kUnstable, "predicted state is in the singular set"};
  if (!fr.stable) {
    const ModelPoint now = evaluate_model(p, load, step.measured_a, true, true);
    const bool now_unstable = now.ok && !now.singular && !now.stable;
    if (recover && now_unstable && fr.conjugate_t > now.conjugate_t) return {};
    char buf[240];
    int n = std::snprintf(buf, sizeof buf,
                          "predicted state is unstable (conjugate point at t = %.4f m of L = %.4f m)",
                          fr.conjugate_t, p.L);
    if (now_unstable && n > 0 && n < static_cast<int>(sizeof buf)) {
      std::snprintf(buf + n, sizeof buf - static_cast<std::size_t>(n),
                    recover ? "; the measured state too (t = %.4f m), and this step goes deeper"
                            : "; the measured state too (t = %.4f m): stability_recovery steps out",
                    now.conjugate_t);
    }
    return {StopReason::kUnstable, buf};
  }
  return {};
}

}  // namespace ftwire::control
