#pragma once
/// @file The whole closed (or open) loop in-process: controller + plant, no DDS. What the unit
/// tests, the demo's dry run and the control experiment use.
///
///     rod::WireParams eta;                       // the controller's model
///     control::ExactModelPlant plant(eta, a_start);
///     control::TaskController ctl(eta, control::ControllerConfig{});
///     control::TaskSpec task;  task.goal = a_goal;
///     auto out = control::run_task(ctl, plant, task);
///     // out.action == Action::kSucceeded, out.error < ε, out.steps
#include <functional>
#include <vector>

#include "ftwire/control/controller.hpp"
#include "ftwire/control/plant.hpp"

namespace ftwire::control {

struct TaskOutcome {
  Action action = Action::kFailed;
  StopReason reason = StopReason::kNone;
  std::string detail;           ///< "<keyword>: <detail>" when not succeeded
  int steps = 0;                ///< commands executed
  double error = 0.0;           ///< final ‖a_g − ã‖ (normalised A metric, measured feedback)
  Vec6 final_a = Vec6::Zero();  ///< final averaged feedback (N·m, N)
  Pose final_b = Pose::Identity();
  std::vector<Decision> decisions;  ///< every decision in order (the last is terminal)
  [[nodiscard]] bool succeeded() const { return action == Action::kSucceeded; }
};

/// Runs `task` to its end: averages config().samples plant samples, updates the controller,
/// moves the plant, repeats. A plant move that fails → kFailed "driver"; one that snaps →
/// kStopped "snap". `observer`, if set, sees every decision as it is made.
TaskOutcome run_task(TaskController& controller, Plant& plant, const TaskSpec& task,
                     const std::function<void(const Decision&)>& observer = {});

}  // namespace ftwire::control
