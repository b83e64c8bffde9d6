#include "ftwire/control/task.hpp"

#include <cmath>

namespace ftwire::control {

const char* to_string(Mode m) {
  switch (m) {
    case Mode::kGoal:
      return "goal";
    case Mode::kTrack:
      return "track";
    case Mode::kOpenLoop:
      return "open-loop";
  }
  return "?";
}

std::optional<std::string> validate(const TaskSpec& task, const ControllerConfig& base) {
  if (task.overrides.gain && !(std::isfinite(*task.overrides.gain) && *task.overrides.gain > 0.0)) {
    return "gain K must be > 0";
  }
  if (task.overrides.tolerance &&
      !(std::isfinite(*task.overrides.tolerance) && *task.overrides.tolerance > 0.0)) {
    return "tolerance epsilon must be > 0";
  }
  if (auto e = apply(base, task.overrides).validate()) return e;
  if (task.mode == Mode::kTrack && task.path.empty()) return "path tracking needs at least one waypoint";
  if ((task.mode == Mode::kGoal || (task.mode == Mode::kOpenLoop && task.path.empty())) &&
      !task.goal.allFinite()) {
    return "goal wrench is not finite";
  }
  for (std::size_t k = 0; k < task.path.size(); ++k) {
    if (!task.path[k].allFinite()) return "waypoint " + std::to_string(k) + " is not finite";
  }
  return std::nullopt;
}

}  // namespace ftwire::control
