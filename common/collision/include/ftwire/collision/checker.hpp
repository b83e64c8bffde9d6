#pragma once
/// @file FCL collision checks of a wire, modelled as a chain of capsules, against a Scene.
///
/// The wire's centreline p_0..p_{m−1} (base wire frame, m) becomes m−1 capsules of radius
/// `radius + margin`, one per segment [p_i, p_{i+1}]. The FCL collision objects (obstacles and
/// capsules) are built once and reused: a query only updates capsule lengths and transforms.
///
/// Distances reported are between the wire's **surface** (radius `radius`, margin not included)
/// and the obstacle's surface, m: positive = clearance, negative = penetration depth. The wire is
/// "in collision" when that distance is below `margin`.
///
/// Not thread-safe: use one checker per thread (construction is cheap).
#include <memory>
#include <vector>

#include "ftwire/collision/scene.hpp"

namespace ftwire::collision {

struct CheckerOptions {
  double radius = 0.001;  ///< wire cross-section radius, m
  double margin = 0.0;    ///< safety margin added to the radius, m (≥ 0)
  /// Gripper shapes are not checked against the wire segments within this arc length of their
  /// own gripper (the wire leaves the gripper there), m.
  double gripper_exclusion = 0.03;
};

/// Nearest (or deepest) contact between the wire and one obstacle.
struct Contact {
  /// Index into Scene::obstacles of the thing hit; −1 when the wire touches a gripper shape
  /// (then `gripper` says which).
  int obstacle = -1;
  /// Index into Scene::grippers when a gripper shape is involved (wire–gripper or
  /// gripper–obstacle pair), −1 otherwise.
  int gripper = -1;
  std::string name;       ///< name of the obstacle (or of the gripper shape if obstacle == −1)
  int segment = -1;       ///< wire segment [p_i, p_{i+1}] index i; −1 for a gripper–obstacle pair
  double distance = 0.0;  ///< surface-to-surface, m; < 0 is penetration depth (see file doc)
  Vec3 point_wire = Vec3::Zero();      ///< witness point on the wire's surface, base frame, m
  Vec3 point_obstacle = Vec3::Zero();  ///< witness point on the obstacle's surface, base frame, m
  /// Unit normal in the base frame pointing from the obstacle towards the wire: the direction in
  /// which the obstacle pushes the wire (for the simulator's contact force). For a
  /// gripper–obstacle pair, from the obstacle towards the gripper shape. When penetrating, the
  /// witness points are FCL's contact point (approximate) and the normal FCL's contact normal.
  Vec3 normal = Vec3::Zero();
};

struct CheckResult {
  bool in_collision = false;  ///< some distance < margin
  /// Smallest surface distance over all pairs, m (+inf for an empty scene or when distances were
  /// not requested and nothing collides).
  double min_distance = 0.0;
  /// Nearest pair (meaningful when the scene has at least one obstacle or gripper pair).
  Contact nearest;
  /// One contact per obstacle/gripper shape closer than margin (the deepest pair for each).
  std::vector<Contact> contacts;
};

class CollisionChecker {
 public:
  CollisionChecker(const Scene& scene, const CheckerOptions& options);
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// Fast yes/no: does the wire (radius + margin), or a gripper shape, touch an obstacle?
  /// `tip` is b, used to place gripper shapes attached to the second gripper.
  /// Stops at the first hit; uses AABB culling before FCL's narrow phase.
  bool in_collision(const std::vector<Vec3>& points, const Pose& tip = Pose::Identity());

  /// Full query: collision flag, per-obstacle contacts, minimum distance and nearest pair with
  /// witness points and normal. Slower than in_collision (a distance query per segment/obstacle
  /// pair, culled by a running lower bound).
  CheckResult check(const std::vector<Vec3>& points, const Pose& tip = Pose::Identity());

  /// Smallest surface distance (m) of the wire to any obstacle (see check()).
  double min_distance(const std::vector<Vec3>& points, const Pose& tip = Pose::Identity());

  [[nodiscard]] const Scene& scene() const;
  [[nodiscard]] const CheckerOptions& options() const;
  /// Number of narrow-phase FCL calls since construction (for benchmarks).
  [[nodiscard]] long long narrowphase_calls() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftwire::collision
