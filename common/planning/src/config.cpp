#include "ftwire/planning/config.hpp"

#include <ompl/util/RandomNumbers.h>

#include <cmath>

#include "ftwire/planning/planner_factory.hpp"

namespace ftwire::planning {

bool Workspace::contains(const Vec3& p) const {
  switch (kind) {
    case Kind::kNone:
      return true;
    case Kind::kBox:
      return ((p - centre).cwiseAbs() - half_extents).maxCoeff() <= 0.0;
    case Kind::kSphere:
      return (p - centre).norm() <= radius;
  }
  return false;
}

std::optional<std::string> PlannerConfig::validate() const {
  if (!bound_hat.allFinite() || bound_hat.minCoeff() <= 0.0) return "bound_hat must be finite and > 0";
  if (!(collision_margin >= 0.0) || !std::isfinite(collision_margin)) return "collision_margin must be >= 0";
  if (!(motion_resolution > 0.0) || !std::isfinite(motion_resolution)) return "motion_resolution must be > 0";
  if (!(range > 0.0)) return "range must be > 0";
  if (!(time_limit > 0.0)) return "time_limit must be > 0";
  if (!(refine_time >= 0.0)) return "refine_time must be >= 0";
  if (!(goal_tolerance > 0.0)) return "goal_tolerance must be > 0";
  if (!(simplify_time >= 0.0)) return "simplify_time must be >= 0";
  if (waypoints < 0 || waypoints == 1) return "waypoints must be 0 or >= 2";
  if (workspace.kind == Workspace::Kind::kBox && !(workspace.half_extents.minCoeff() > 0.0)) {
    return "workspace box half_extents must be > 0";
  }
  if (workspace.kind == Workspace::Kind::kSphere && !(workspace.radius > 0.0)) {
    return "workspace sphere radius must be > 0";
  }
  bool known = false;
  for (const auto& n : planner_names()) known = known || n == planner;
  if (!known) return "unknown planner '" + planner + "'";
  return std::nullopt;
}

bool seed_ompl(std::uint32_t seed) {
  if (ompl::RNG::getSeed() == seed) return true;
  ompl::RNG::setSeed(seed);
  return ompl::RNG::getSeed() == seed;
}

}  // namespace ftwire::planning
