#pragma once
/// @file A planning problem from a scene file's `problem:` section (deploy/scenes/*.yaml):
/// wire parameters, start and goal wrenches, margin and workspace.
#include <string>

#include "ftwire/collision/scene.hpp"
#include "ftwire/planning/config.hpp"

namespace ftwire::planning {

struct Problem {
  collision::Scene scene;
  rod::WireParams wire;       ///< c (N·m²), L (m), radius (m)
  Vec6 start = Vec6::Zero();  ///< SI
  Vec6 goal = Vec6::Zero();   ///< SI
  PlannerConfig config;       ///< defaults plus collision_margin and workspace from the file
};

/// Reads a scene file with a `problem:` section. Wrenches are given either in SI (`start`,
/// `goal`: [τ1, τ2, τ3, f1, f2, f3], N·m and N) or normalised (`start_hat`, `goal_hat`).
/// @throws collision::SceneError with a one-line "<file>: ..." message.
Problem load_problem(const std::string& path);

}  // namespace ftwire::planning
