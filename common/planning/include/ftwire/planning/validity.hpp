#pragma once
/// @file State validity: not singular, stable, not self-intersecting, collision-free with
/// margin, second gripper inside the workspace.
#include <ompl/base/StateValidityChecker.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <mutex>
#include <string>
#include <unordered_map>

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
///
/// Verdicts of OMPL states are cached by their exact normalised coordinates (bounded:
/// `kCacheCapacity` entries, cleared by reset_checks()), so a state checked again — the same
/// interpolation point i/n of an edge checked by the planner, the simplifier and the waypoint
/// builder — costs a hash lookup instead of a forward-model call.
class WireValidityChecker : public ompl::base::StateValidityChecker {
 public:
  WireValidityChecker(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const WireStateSpace> space,
                      const collision::Scene& scene, const PlannerConfig& config);

  bool isValid(const ompl::base::State* state) const override;
  /// Full verdict for a (SI), with the reason and, for collisions, the obstacle (never cached).
  [[nodiscard]] Validity check(const Vec6& a) const;
  /// Verdict of an OMPL state, from the cache when this exact state was checked before (an
  /// invalid verdict from the cache has no model sample).
  [[nodiscard]] Validity check_state(const ompl::base::State* state) const;
  /// Surface clearance (m) of a model sample's wire (and gripper shapes) to the nearest obstacle
  /// (+inf if the scene is empty).
  [[nodiscard]] double clearance_of(const ModelSample& sample) const;

  /// Validity checks asked for (cached or not) since reset_checks().
  [[nodiscard]] long long checks() const { return checks_.load(); }
  /// Forward-model evaluations (cache misses that reached the model) since reset_checks().
  [[nodiscard]] long long evaluations() const { return evaluations_.load(); }
  /// Resets the counters and empties the cache (call between problems).
  void reset_checks();

  static constexpr std::size_t kCacheCapacity = 20000;

 private:
  using Key = std::array<double, 6>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept;
  };
  [[nodiscard]] Validity evaluate(const Vec6& a) const;

  std::shared_ptr<const WireStateSpace> space_;
  PlannerConfig config_;
  mutable std::mutex mutex_;
  mutable collision::CollisionChecker collision_;
  mutable std::atomic<long long> checks_{0};
  mutable std::atomic<long long> evaluations_{0};
  mutable std::mutex cache_mutex_;
  mutable std::unordered_map<Key, Validity, KeyHash> cache_;
};

}  // namespace ftwire::planning
