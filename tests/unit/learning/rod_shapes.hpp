#pragma once
/// @file Test helper of the learning tests: the analytic (gravity-free) shape of a wire state.
#include <gtest/gtest.h>

#include <vector>

#include "ftwire/geometry/types.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::learning::test {

/// Kirchhoff shape of a (N·m, N, base wire frame) on `p`: `points` nodes at equal arc length (m,
/// base wire frame). A failed solve is a test failure (and an empty shape).
inline std::vector<geometry::Vec3> rod_shape(const rod::WireParams& p, const geometry::Vec6& a, int points) {
  rod::ForwardOptions fo;
  fo.points = points;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  const auto r = rod::forward(p, a, fo);
  EXPECT_TRUE(r.ok) << r.error;
  return r.points;
}

}  // namespace ftwire::learning::test
