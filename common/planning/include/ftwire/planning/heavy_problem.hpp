#pragma once
/// @file A planning problem posed for another wire, and for the heavy (gravity-loaded) wire.
///
/// Scene files give start and goal as weightless wrenches of one wire. These helpers re-pose the
/// same problem for the wire actually used: with other stiffness and length (start and goal keep
/// their normalised coordinates, rod/metric.hpp), and with gravity (start and goal become the
/// heavy wire's equilibria at the same gripper poses). Frames and units as in DESIGN.md §3:
/// wrenches (N·m, N) and poses (m) in the base wire frame, gravity in m/s².
/// Defined only when ftwire::rod is built.
#include <optional>
#include <string>

#include "ftwire/planning/problem.hpp"

namespace ftwire::planning {

/// The problem for wire `wire` (c, L, radius): start and goal keep their normalised coordinates,
/// i.e. the same weightless shapes when c1/c2 is the same. Everything else is unchanged.
[[nodiscard]] Problem rescaled_problem(const Problem& problem, const rod::WireParams& wire);

/// Start and goal gripper poses b_s, b_g of the weightless problem and the heavy wire's stable
/// equilibria there (load continuation from the weightless solution, rod::continue_load, so the
/// same branch).
struct HeavyProblem {
  bool ok = false;
  std::string error;                ///< why not (unstable or no equilibrium at b_s or b_g)
  Problem problem;                  ///< start and goal replaced by the heavy equilibria
  Pose b_start = Pose::Identity();  ///< b_s
  Pose b_goal = Pose::Identity();   ///< b_g
};

/// `line_density_kg_m`: ρA (kg/m); `gravity_base`: g in the base wire frame (m/s²). ρA = 0 or
/// g = 0 keeps start and goal (and still gives b_s, b_g).
[[nodiscard]] HeavyProblem heavy_problem(const Problem& problem, double line_density_kg_m,
                                         const Vec3& gravity_base);

}  // namespace ftwire::planning
