#pragma once
/// @file Safety checks of the controller as pure functions and small state: stop reasons,
/// workspace box, stability of the predicted configuration, staleness of the feedback.
#include <algorithm>
#include <cstdint>
#include <string>

#include "ftwire/control/control_law.hpp"

namespace ftwire::control {

/// Why a task ended without success. The keyword (to_string) starts every TaskStatus reason.
enum class StopReason {
  kNone,
  kStopRequest,  ///< "stop": an operator STOP request
  kCollision,    ///< "collision": COLLISION event from the simulator or a collision monitor
  kSnap,         ///< "snap": the wire left its equilibrium (SNAP event, or the plant says so)
  kStale,        ///< "stale": no valid wire state within the timeout
  kUnstable,     ///< "unstable": the predicted next configuration is unstable or singular
  kWorkspace,    ///< "workspace": the step's target pose leaves the workspace box or the reach
  kBudget,       ///< "budget": step budget used up before ‖a_g − ã‖ < ε
  kModel,        ///< "model": the forward model failed or the feedback is not finite
  kDriver,       ///< "driver": the arm refused or did not execute a command
  kPreempted,    ///< "preempted": a newer task replaced this one
  kBadInput,     ///< "bad input": the task or configuration is invalid
};
const char* to_string(StopReason r);

/// Verdict of a check; ok() when reason == kNone. text() = "<keyword>: <detail>".
struct Verdict {
  StopReason reason = StopReason::kNone;
  std::string detail;
  [[nodiscard]] bool ok() const { return reason == StopReason::kNone; }
  [[nodiscard]] std::string text() const;
};

/// Refuses a target pose b (base wire frame) whose translation leaves the box.
Verdict check_workspace(const WorkspaceBox& box, const Pose& target);

/// Refuses a target pose b (base wire frame) farther than reach_m (m) from the base: the
/// inextensible wire does not allow it (ControllerConfig::max_reach).
Verdict check_reach(double reach_m, const Pose& target);

/// Stability of the configuration a step leads to (model p, measured ã, step from
/// compute_step()): kLinear evaluates forward(step.predicted_a), kShoot the equilibrium at
/// Γ(ã)·exp(δb) shot from step.predicted_a. Unstable, singular, or no equilibrium → kUnstable.
/// The model carries the weight `load` (forward_model.hpp; default weightless).
/// `recover`: when the measured ã itself is unstable in the model (the wire rests where the
/// model says it cannot, e.g. after a fault left the arm in a pose the model gets wrong), a
/// predicted state that is unstable too is accepted if its conjugate point lies farther from
/// the base than ã's (arc length t, m): the step moves towards the model's stable region, the
/// only way back to where its guarantees hold. A step deeper in is refused. Without `recover`
/// the refusal says that ã is unstable too.
Verdict check_predicted_stability(const rod::WireParams& p, const Step& step, Prediction how,
                                  const Loading& load = {}, bool recover = false);

/// Staleness of a feedback stream: stale when no valid sample arrived within `timeout_s` of the
/// last valid one, or of reset() when none has arrived since. Times in ns of one monotonic clock.
class StalenessMonitor {
 public:
  explicit StalenessMonitor(double timeout_s = 0.5)
      : timeout_ns_(static_cast<std::int64_t>(timeout_s * 1e9)) {}
  void reset(std::int64_t now_ns) { last_ns_ = now_ns; }
  void valid_sample(std::int64_t now_ns) { last_ns_ = std::max(last_ns_, now_ns); }
  [[nodiscard]] bool stale(std::int64_t now_ns) const { return now_ns - last_ns_ > timeout_ns_; }
  /// Seconds since the last valid sample (or reset()).
  [[nodiscard]] double age_s(std::int64_t now_ns) const {
    return static_cast<double>(now_ns - last_ns_) * 1e-9;
  }
  [[nodiscard]] double timeout_s() const { return static_cast<double>(timeout_ns_) * 1e-9; }
  /// Time of the last valid sample (or of reset()), ns.
  [[nodiscard]] std::int64_t last_ns() const { return last_ns_; }

 private:
  std::int64_t timeout_ns_;
  std::int64_t last_ns_ = 0;
};

}  // namespace ftwire::control
