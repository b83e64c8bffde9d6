#include "ftwire/control/open_loop.hpp"

#include <algorithm>

#include "ftwire/control/forward_model.hpp"

namespace ftwire::control {

std::vector<Vec6> straight_line(const Vec6& a0, const Vec6& a1, int n) {
  n = std::max(2, n);
  std::vector<Vec6> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n - 1);
    out.push_back((1.0 - t) * a0 + t * a1);
  }
  return out;
}

OpenLoopPlan plan_open_loop(const rod::WireParams& p, const Pose& b0, const Vec6& a0,
                            const std::vector<Vec6>& states, bool check_stability, const Loading& load) {
  OpenLoopPlan plan;
  if (states.empty()) {
    plan.error = "open loop needs at least one state";
    return plan;
  }
  // The same evaluation as the states' (its discretisation can depend on the flags), so that
  // b_k = Γ(a_k) exactly on the exact model.
  const ModelPoint f0 = evaluate_model(p, load, a0, check_stability, check_stability);
  if (!f0.ok) {
    plan.error = "forward model failed at the start state: " + f0.error;
    return plan;
  }
  const Pose anchor = b0 * f0.tip.inverse();
  for (std::size_t k = 0; k < states.size(); ++k) {
    const ModelPoint fr = evaluate_model(p, load, states[k], check_stability, check_stability);
    if (!fr.ok) {
      plan.error = "state " + std::to_string(k) + ": forward model failed: " + fr.error;
      return plan;
    }
    if (check_stability && (fr.singular || !fr.stable)) {
      plan.error = "state " + std::to_string(k) + " of the open-loop path is " +
                   (fr.singular ? "singular" : "unstable");
      return plan;
    }
    plan.poses.push_back(anchor * fr.tip);
    plan.states.push_back(states[k]);
  }
  plan.ok = true;
  return plan;
}

}  // namespace ftwire::control
