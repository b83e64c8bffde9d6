#include "ftwire/control/runner.hpp"

#include <cmath>

#include "ftwire/control/wrench_averager.hpp"

namespace ftwire::control {
namespace {
Vec6 average(Plant& plant, int n) {
  WrenchAverager avg(n);
  for (int k = 0; k < 4 * n && !avg.ready(); ++k) avg.add(plant.sample());
  return avg.mean().value_or(Vec6::Constant(NAN));
}
}  // namespace

TaskOutcome run_task(TaskController& controller, Plant& plant, const TaskSpec& task,
                     const std::function<void(const Decision&)>& observer) {
  TaskOutcome out;
  const int n = controller.config().samples;
  Vec6 a = average(plant, n);
  if (auto e = controller.start(task, plant.pose(), a)) {
    out.action = Action::kFailed;
    out.reason = StopReason::kBadInput;
    out.detail = "bad input: " + *e;
    out.final_a = a;
    out.final_b = plant.pose();
    return out;
  }
  while (true) {
    Decision d = controller.update(plant.pose(), a);
    if (d.action == Action::kMove) {
      const PlantMove m = plant.move_to(d.target);
      if (!m.ok || m.snapped) {
        d.action = m.ok ? Action::kStopped : Action::kFailed;
        d.reason = m.ok ? StopReason::kSnap : StopReason::kDriver;
        d.detail = m.ok ? "the wire's equilibrium at the commanded pose is unstable" : m.error;
      } else {
        ++out.steps;
        a = average(plant, d.samples > 0 ? d.samples : n);
      }
    } else if (d.action == Action::kMeasure) {
      a = average(plant, d.samples > 0 ? d.samples : n);
    }
    out.decisions.push_back(d);
    if (observer) observer(d);
    if (d.terminal()) {
      out.action = d.action;
      out.reason = d.reason;
      out.detail = d.reason_text();
      out.error = d.error;
      break;
    }
  }
  out.final_a = a;
  out.final_b = plant.pose();
  return out;
}

}  // namespace ftwire::control
