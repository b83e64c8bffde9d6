#pragma once
// Shared fixtures: the Nitinol 2 mm, L = 0.82 m scenes of deploy/scenes.
#include <string>

#include "ftwire/planning/planner.hpp"
#include "ftwire/planning/problem.hpp"
#include "ftwire/test/time_scale.hpp"

namespace ftwire::planning::test {

inline std::string scene_path(const std::string& name) {
  return std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/" + name + ".yaml";
}

/// The factor on the planner's wall-clock budget in sanitizer builds (tests/support time_scale.hpp).
using ftwire::test::time_scale;

/// The scene's problem, with its planner time limit scaled by time_scale().
inline Problem load_scene(const std::string& name) {
  Problem p = load_problem(scene_path(name));
  p.config.time_limit *= time_scale();
  return p;
}

/// a (SI) from normalised coordinates for the problem's wire.
inline Vec6 from_hat(const Problem& p, const Vec6& x) {
  Vec6 a;
  a.head<3>() = x.head<3>() * (p.wire.c(1) / p.wire.L);
  a.tail<3>() = x.tail<3>() * (p.wire.c(1) / (p.wire.L * p.wire.L));
  return a;
}

inline Vec6 hat(double t1, double t2, double t3, double f1, double f2, double f3) {
  return (Vec6() << t1, t2, t3, f1, f2, f3).finished();
}

}  // namespace ftwire::planning::test
