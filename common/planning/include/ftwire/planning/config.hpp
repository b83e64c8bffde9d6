#pragma once
/// @file Planner configuration. Lengths in m, times in s, A-space quantities in the normalised
/// (dimensionless) coordinates of rod/metric.hpp: â = (τ·L/c2, f·L²/c2).
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/planning/model.hpp"

namespace ftwire::planning {

/// Region the second gripper's wire-frame origin (b's translation, base wire frame) must stay in.
struct Workspace {
  enum class Kind { kNone, kBox, kSphere };
  Kind kind = Kind::kNone;
  Vec3 centre = Vec3::Zero();        ///< m
  Vec3 half_extents = Vec3::Zero();  ///< box: half edge lengths, m
  double radius = 0.0;               ///< sphere: radius, m
  [[nodiscard]] bool contains(const Vec3& p) const;
};

struct PlannerConfig {
  /// Bounds of the state space in normalised coordinates (per axis, symmetric: [−bound, bound]).
  /// Default ±(8, 8, 8, 60, 60, 60): torques bending the wire by up to ~8 rad, forces up to
  /// 60 c2/L² (1.5× Euler's clamped-column load 4π² c/L²).
  Vec6 bound_hat = (Vec6() << 8, 8, 8, 60, 60, 60).finished();
  double collision_margin = 0.005;  ///< m, added to the wire radius for the collision test
  Workspace workspace;              ///< second-gripper workspace (kNone: unconstrained)
  /// Motion validator resolution: largest normalised distance between consecutively checked
  /// states along an edge. 0.05 normalised ≈ 2.5 % of the ±1 scale of a moderately bent wire.
  double motion_resolution = 0.05;
  std::string planner = "RRTstar";  ///< RRTstar | RRTConnect | PRMstar | BITstar
  double range = 1.0;               ///< tree extension step (RRT*, RRTConnect), normalised
  double goal_bias = 0.05;          ///< RRT*: probability of sampling the goal
  double time_limit = 5.0;          ///< s, hard limit on the planner's solve()
  /// After the first exact solution, optimising planners (RRT*, PRM*, BIT*) keep improving for
  /// this long (s) and then stop; never past time_limit. 0: stop at the first solution.
  double refine_time = 0.25;
  /// RRTstar only: first find a feasible path with RRTConnect (bidirectional, it threads narrow
  /// passages), insert it into RRT*'s tree as the initial solution, then let RRT* improve it
  /// (sampling, rewiring, path-length objective) for refine_time. false: plain single-tree RRT*
  /// from the start (fails the narrow passage within 5 s).
  bool seed_rrtstar = true;
  /// RRT* (seeded): sample only the informed ellipsoid that can still shorten the best path.
  bool informed_sampling = true;
  double goal_tolerance = 1e-6;  ///< normalised distance at which the goal counts as reached
  bool simplify = true;          ///< shortcut + smooth the path (OMPL PathSimplifier)
  double simplify_time = 0.2;    ///< s, time budget of the simplifier
  /// Number of waypoints in the result (uniform along the path in the normalised metric);
  /// 0: one waypoint per motion-validator check (every one of them was validated while planning).
  int waypoints = 0;
  /// Process-wide seed of OMPL's RNG (see seed_ompl()); applied on the first WirePlanner only.
  std::uint32_t seed = 1;
  /// Lower OMPL's console log level to warnings (OMPL's level is process-wide).
  bool quiet_ompl = true;

  /// Error message if a value is out of range.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Seeds OMPL's random number generator (ompl::RNG::setSeed). OMPL derives every RNG instance's
/// seed from this one, and the seed can only be set before the first RNG is created in the
/// process (later calls have no effect and OMPL logs an error). Call it first in main() for
/// reproducible runs; a process then produces the same sequence of plans for the same sequence
/// of requests. Returns true if the seed is in force (set now, or already equal to `seed`).
bool seed_ompl(std::uint32_t seed);

}  // namespace ftwire::planning
