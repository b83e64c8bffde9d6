#include "ftwire/sim/events.hpp"

namespace ftwire::sim {

const char* to_string(EventType t) {
  switch (t) {
    case EventType::kSnap:
      return "snap";
    case EventType::kCollision:
      return "collision";
    case EventType::kCollisionCleared:
      return "collision_cleared";
    case EventType::kCommandAccepted:
      return "command_accepted";
    case EventType::kCommandRefused:
      return "command_refused";
    case EventType::kGoalReached:
      return "goal_reached";
    case EventType::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

}  // namespace ftwire::sim
