#pragma once
/// @file Discrete events of the simulated world (published by ftwire-sim as Event messages).
#include <cstdint>
#include <string>

#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

enum class EventType {
  kSnap,              ///< the equilibrium lost stability / ended at a fold and jumped to another
  kCollision,         ///< the wire (or a gripper shape) touched an obstacle; motion stopped
  kCollisionCleared,  ///< contact ended
  kCommandAccepted,   ///< a gripper command was accepted (goal includes positioning noise)
  kCommandRefused,    ///< a gripper command was refused (workspace, reach, invalid)
  kGoalReached,       ///< the second gripper reached its (noisy) goal
  kSolverFailure,     ///< no stable equilibrium could be found; the arm was stopped
};

/// "snap", "collision", "collision_cleared", "command_accepted", "command_refused",
/// "goal_reached", "solver_failure".
const char* to_string(EventType t);

struct Event {
  EventType type = EventType::kSnap;
  std::int64_t stamp_ns = 0;     ///< simulation time
  std::string message;           ///< one line for humans
  Vec6 a_before = Vec6::Zero();  ///< snap: base wrench before (base wire frame)
  Vec6 a_after = Vec6::Zero();   ///< snap: after
  std::string obstacle;          ///< collision: name of the obstacle
  Vec3 point = Vec3::Zero();     ///< collision: contact point on the wire, base wire frame, m
  Vec3 normal = Vec3::Zero();    ///< collision: unit normal, obstacle → wire, base wire frame
};

}  // namespace ftwire::sim
