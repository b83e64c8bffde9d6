#pragma once
// RRT* whose tree can be seeded with a feasible path (private to ftwire::planning).
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

namespace ftwire::planning::detail {

/// og::RRTstar plus seed(): after setup(), inserts a valid path from the problem's start to its
/// goal as a branch of the tree (costs from the optimisation objective) and records it as the
/// current best solution. solve() then continues with RRT*'s own sampling, extension and
/// rewiring, so the returned path is never worse than the seed and improves as RRT* runs; with
/// informed sampling on, samples are drawn only from the ellipsoid that can still improve it.
class SeededRRTstar : public ompl::geometric::RRTstar {
 public:
  using ompl::geometric::RRTstar::RRTstar;

  /// `path` must start at the start state and end in the goal, every edge valid (a solution of
  /// another planner on the same SpaceInformation). Returns false (tree untouched) otherwise.
  bool seed(const ompl::geometric::PathGeometric& path);
};

}  // namespace ftwire::planning::detail
