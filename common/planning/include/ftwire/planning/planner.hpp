#pragma once
/// @file Plans wire motions in A-space: validates start and goal, runs an OMPL planner with a
/// path-length objective, simplifies and interpolates the path, and predicts b and the shape
/// at every waypoint.
#include <memory>
#include <string>
#include <vector>

#include "ftwire/collision/scene.hpp"
#include "ftwire/planning/config.hpp"
#include "ftwire/planning/goal.hpp"
#include "ftwire/planning/validity.hpp"

namespace ftwire::planning {

struct PlanRequest {
  Vec6 start = Vec6::Zero();  ///< current a (SI)
  GoalSpec goal;
  std::string planner;      ///< empty: config.planner
  double time_limit = 0.0;  ///< s; ≤ 0: config.time_limit
};

enum class PlanStatus {
  kSuccess,
  kBadRequest,     ///< unknown planner, non-finite input
  kInvalidStart,   ///< start not valid (reason in PlanResult::reason)
  kInvalidGoal,    ///< goal not valid or goal shape cannot be fitted
  kTimeout,        ///< no exact solution within the time limit (unreachable or too hard)
  kInternalError,  ///< a returned waypoint failed re-validation (a bug: please report)
};
const char* to_string(PlanStatus s);

struct Waypoint {
  Vec6 a = Vec6::Zero();      ///< wire state, SI
  Pose b = Pose::Identity();  ///< predicted second-gripper pose, base wire frame
  std::vector<Vec3> shape;    ///< predicted centreline, base wire frame, m
  double clearance = 0.0;     ///< wire surface to nearest obstacle, m (+inf: none)
};

struct PlanResult {
  PlanStatus status = PlanStatus::kBadRequest;
  std::string reason;               ///< one line, empty on success
  std::vector<Waypoint> waypoints;  ///< start first, goal last
  Vec6 goal_a = Vec6::Zero();       ///< resolved goal wrench, SI
  std::string goal_source;          ///< see ResolvedGoal::source
  std::string planner;
  double planning_time = 0.0;       ///< s, solve() only (seeded RRT*: RRTConnect + RRT* refinement)
  double postprocess_time = 0.0;    ///< s, simplification + waypoints (b, shape, clearance)
  double total_time = 0.0;          ///< s, validation + solve + post-processing
  double path_length = 0.0;         ///< normalised A-space length of the returned path
  long long validity_checks = 0;    ///< state validity checks during this request (cached or not)
  long long model_evaluations = 0;  ///< forward-model calls during this request (cache misses)
  [[nodiscard]] bool ok() const { return status == PlanStatus::kSuccess; }
};

/// One planner per scene and model. Not re-entrant: one plan() at a time per instance (use one
/// instance per thread for concurrency).
class WirePlanner {
 public:
  WirePlanner(std::shared_ptr<const WireModel> model, const collision::Scene& scene,
              const PlannerConfig& config, std::shared_ptr<const ShapeEncoder> encoder = nullptr);
  ~WirePlanner();
  WirePlanner(const WirePlanner&) = delete;
  WirePlanner& operator=(const WirePlanner&) = delete;

  PlanResult plan(const PlanRequest& request);

  /// Independent verdict for a (SI) with this planner's scene and configuration.
  [[nodiscard]] Validity check(const Vec6& a) const;
  [[nodiscard]] const PlannerConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftwire::planning
