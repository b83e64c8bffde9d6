#pragma once
// Shared fixtures: the Nitinol 2 mm, L = 0.82 m scenes of deploy/scenes.
#include <string>

#include "ftwire/planning/planner.hpp"
#include "ftwire/planning/problem.hpp"

namespace ftwire::planning::test {

inline std::string scene_path(const std::string& name) {
  return std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/" + name + ".yaml";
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
