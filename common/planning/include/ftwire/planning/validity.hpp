#pragma once
/// @file State validity: not singular, stable, not self-intersecting, collision-free with
/// margin, second gripper inside the workspace.
#include <ompl/base/StateValidityChecker.h>

#include <atomic>
#include <mutex>
#include <string>

#include "ftwire/collision/checker.hpp"
#include "ftwire/planning/state_space.hpp"

namespace ftwire::planning {

enum class Invalidity {
  kNone,         ///< valid
  kOutOfBounds,  ///< outside the state-space bounds
  kModelFailed,  ///< the forward model returned an error
  kSingular,     ///< straight wire under pure axial force or torque
  kUnstable,     ///< conjugate point on (0, L]
  kSelfIntersecting,
  kOutsideWorkspace,  ///< b outside the arm workspace
  kCollision,         ///< wire or gripper shape within margin of an obstacle
};
const char* to_string(Invalidity r);

struct Validity {
  Invalidity reason = Invalidity::kNone;
  std::string detail;  ///< e.g. "wire segment 31 within margin of 'left_post' (distance 2.1 mm)"
  ModelSample sample;  ///< the model's answer (points, b) when it was evaluated
  [[nodiscard]] bool valid() const { return reason == Invalidity::kNone; }
  /// One line: "unstable" or "collision: wire segment 31 ...".
  [[nodiscard]] std::string message() const;
};

/// OMPL validity checker. Checks in order of cost: bounds, model (singular, stable,
/// self-intersection), workspace, collision (FCL fast path). Thread-safe (serialised by a
/// mutex, the FCL objects are shared); counts checks for benchmarks.
class WireValidityChecker : public ompl::base::StateValidityChecker {
 public:
  WireValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const WireStateSpace> space,
                      const collision::Scene& scene, const PlannerConfig& config);

  bool isValid(const ompl::base::State* state) const override;
  /// Full verdict for a (SI), with the reason and, for collisions, the obstacle.
  [[nodiscard]] Validity check(const Vec6& a) const;
  /// Surface clearance (m) of a model sample's wire (and gripper shapes) to the nearest obstacle
  /// (+inf if the scene is empty).
  [[nodiscard]] double clearance_of(const ModelSample& sample) const;

  [[nodiscard]] long long checks() const { return checks_.load(); }
  void reset_checks() { checks_ = 0; }

 private:
  std::shared_ptr<const WireStateSpace> space_;
  PlannerConfig config_;
  mutable std::mutex mutex_;
  mutable collision::CollisionChecker collision_;
  mutable std::atomic<long long> checks_{0};
};

}  // namespace ftwire::planning
