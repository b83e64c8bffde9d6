#pragma once
/// @file What one controller task is asked to do, independent of DDS (a TaskRequest maps to it).
#include <optional>
#include <string>
#include <vector>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

enum class Mode {
  kGoal,      ///< closed-loop goal reach: drive ã to `goal`
  kTrack,     ///< closed-loop path tracking over the waypoints of `path` (last one = goal)
  kOpenLoop,  ///< poses of a straight line in A (or of `path`) predicted once, no feedback
};
const char* to_string(Mode m);

struct TaskSpec {
  Mode mode = Mode::kGoal;
  Vec6 goal = Vec6::Zero();  ///< kGoal, and kOpenLoop with an empty path: goal wrench (N·m, N)
  /// kTrack: waypoints in A (N·m, N), visited in order, the last is the goal. kOpenLoop: if
  /// not empty, the states whose predicted poses are executed (instead of the straight line).
  std::vector<Vec6> path;
  Overrides overrides;  ///< per-task gain / tolerance / step budget

  /// The final goal in A: `goal`, or the last waypoint of a non-empty path.
  [[nodiscard]] Vec6 final_goal() const { return path.empty() ? goal : path.back(); }
};

/// One line naming what is wrong with the task (NaN wrench, empty path for kTrack, K ≤ 0, …),
/// or nothing. `base` is the configuration the overrides apply to.
[[nodiscard]] std::optional<std::string> validate(const TaskSpec& task, const ControllerConfig& base);

}  // namespace ftwire::control
