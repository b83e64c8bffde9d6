/// Random start/goal pairs of the control experiment: every pair re-checked independently
/// (forward model of each end reproduces its pose, both ends and the straight line between them
/// stable, the chain from one pair's goal to the next start stable, distance and reach bounds),
/// deterministic under its seed, and a clear failure when no pair can satisfy the bounds.
#include <gtest/gtest.h>

#include "ftwire/control/experiment_pairs.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {
namespace {

const rod::WireParams kWire{};  // Nitinol 2 mm, L = 0.82 m

struct Reference {
  Vec6 a;
  Pose b;
};

/// A stable, non-planar reference configuration and its tip pose.
Reference reference() {
  Vec6 h;
  h << 0.3, 0.5, 2.0, 1.0, 0.5, 0.3;  // normalised
  Reference r;
  r.a = rod::denormalise(kWire, h);
  rod::ForwardOptions fo;
  fo.points = 2;
  const auto f = rod::forward(kWire, r.a, fo);
  EXPECT_TRUE(f.ok && f.stable && !f.singular);
  r.b = f.tip;
  return r;
}

bool stable(const Vec6& a) {
  rod::ForwardOptions fo;
  fo.points = 2;
  const auto f = rod::forward(kWire, a, fo);
  return f.ok && f.stable && !f.singular;
}

TEST(ExperimentPairs, EveryPairSatisfiesItsContract) {
  const auto ref = reference();
  std::string error;
  const auto pairs = random_pairs(kWire, ref.b, ref.a, 6, 3, PairOptions{}, &error);
  ASSERT_TRUE(pairs) << error;
  ASSERT_EQ(pairs->size(), 6U);
  Vec6 prev = ref.a;
  for (const auto& q : *pairs) {
    rod::ForwardOptions fo;
    fo.points = 2;
    const auto fs = rod::forward(kWire, q.start, fo);
    const auto fg = rod::forward(kWire, q.goal, fo);
    ASSERT_TRUE(fs.ok && fg.ok);
    // Γ(start) = b_start and Γ(goal) = b_goal: the shots solved their boundary value problems.
    EXPECT_LT(geometry::log_se3(q.b_start.inverse() * fs.tip).norm(), 1e-6);
    EXPECT_LT(geometry::log_se3(q.b_goal.inverse() * fg.tip).norm(), 1e-6);
    EXPECT_LE(q.b_start.translation().norm(), 0.9 * kWire.L + 1e-12);
    EXPECT_LE(q.b_goal.translation().norm(), 0.9 * kWire.L + 1e-12);
    EXPECT_GE(rod::distance(kWire, q.start, q.goal), 0.3);
    EXPECT_NEAR(q.distance, rod::distance(kWire, q.start, q.goal), 1e-12);
    // The goal pose is within the drawn displacement of the start pose (|ω_i| ≤ 0.25, |v_i| ≤ 0.05).
    const Vec6 xi = geometry::log_se3(q.b_start.inverse() * q.b_goal);
    EXPECT_LE(xi.head<3>().lpNorm<Eigen::Infinity>(), 0.25 + 1e-9);
    EXPECT_LE(xi.tail<3>().lpNorm<Eigen::Infinity>(), 0.05 + 1e-9);
    for (int k = 0; k <= 10; ++k) {
      const double s = k / 10.0;
      EXPECT_TRUE(stable(q.start + s * (q.goal - q.start))) << "pair line at s = " << s;
      EXPECT_TRUE(stable(prev + s * (q.start - prev))) << "chain line at s = " << s;
    }
    prev = q.goal;
  }
}

TEST(ExperimentPairs, DeterministicUnderTheSeed) {
  const auto ref = reference();
  const auto a = random_pairs(kWire, ref.b, ref.a, 3, 11);
  const auto b = random_pairs(kWire, ref.b, ref.a, 3, 11);
  const auto c = random_pairs(kWire, ref.b, ref.a, 3, 12);
  ASSERT_TRUE(a && b && c);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*a)[i].start, (*b)[i].start);
    EXPECT_EQ((*a)[i].goal, (*b)[i].goal);
  }
  EXPECT_GT(((*a)[0].start - (*c)[0].start).norm(), 1e-6);
}

TEST(ExperimentPairs, ImpossibleBoundsFailWithAReason) {
  const auto ref = reference();
  PairOptions o;
  o.min_distance = 1e6;
  o.max_attempts_per_pair = 5;
  std::string error;
  EXPECT_FALSE(random_pairs(kWire, ref.b, ref.a, 2, 1, o, &error));
  EXPECT_NE(error.find("found only 0 of 2"), std::string::npos) << error;
}

TEST(ExperimentPairs, StraightLineStabilityMatchesTheEnds) {
  const auto ref = reference();
  EXPECT_TRUE(straight_line_stable(kWire, ref.a, ref.a, 4));
  // A straight wire under pure axial force is singular: a line ending there is refused.
  Vec6 singular = Vec6::Zero();
  singular(3) = 0.1;
  EXPECT_FALSE(straight_line_stable(kWire, ref.a, singular, 4));
}

}  // namespace
}  // namespace ftwire::control
