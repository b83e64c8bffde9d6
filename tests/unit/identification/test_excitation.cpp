/// Excitation planner: targets inside the workspace limits, deterministic under a seed, every
/// predicted configuration stable and reproducing its target with the model.
#include <gtest/gtest.h>

#include <numbers>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/excitation.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::identification {
namespace {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

rod::WireParams nitinol() {
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  return p;
}

/// A stable, generic start configuration (normalised wrench (0.8, 2, −1.5, 1, 3, −2)).
Vec6 start_state(const rod::WireParams& p) {
  return rod::denormalise(p, (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished());
}

rod::ForwardResult model(const rod::WireParams& p, const Vec6& a) {
  rod::ForwardOptions o;
  o.points = 2;
  o.self_intersection = false;
  return rod::forward(p, a, o);
}

TEST(Excitation, PosesWithinLimitsStableAndConsistent) {
  const auto p = nitinol();
  const Vec6 a0 = start_state(p);
  const auto start = model(p, a0);
  ASSERT_TRUE(start.ok && start.stable);
  ExcitationOptions opt;
  opt.poses = 10;
  opt.seed = 7;
  const ExcitationPlan plan = plan_excitation(p, a0, start.tip, opt);
  ASSERT_TRUE(plan.ok) << plan.error;
  ASSERT_EQ(plan.poses.size(), 10U);
  Pose prev = start.tip;
  for (const auto& pose : plan.poses) {
    EXPECT_LE((pose.b.translation() - start.tip.translation()).norm(), opt.max_translation_m + 1e-12);
    EXPECT_LE(geometry::log_so3(start.tip.linear().transpose() * pose.b.linear()).norm(),
              opt.max_rotation_rad + 1e-12);
    const Vec6 step = geometry::log_se3(prev.inverse() * pose.b);
    EXPECT_LE(step.head<3>().norm(), opt.step_rotation_rad + 1e-9);
    EXPECT_LE(step.tail<3>().norm(), opt.step_translation_m + 1e-9);
    EXPECT_GT(step.norm(), 0.0);
    const auto at = model(p, pose.a);
    ASSERT_TRUE(at.ok) << at.error;
    EXPECT_TRUE(at.stable);
    EXPECT_FALSE(rod::is_singular(p, pose.a));
    const Vec6 err = geometry::log_se3(at.tip.inverse() * pose.b);
    EXPECT_LT(err.head<3>().norm(), 1e-3);
    EXPECT_LT(err.tail<3>().norm(), 1e-3 * p.L);
    prev = pose.b;
  }
}

TEST(Excitation, DeterministicUnderSeed) {
  const auto p = nitinol();
  const Vec6 a0 = start_state(p);
  const Pose b0 = model(p, a0).tip;
  ExcitationOptions opt;
  opt.seed = 3;
  const auto x = plan_excitation(p, a0, b0, opt);
  const auto y = plan_excitation(p, a0, b0, opt);
  ASSERT_TRUE(x.ok && y.ok);
  ASSERT_EQ(x.poses.size(), y.poses.size());
  for (std::size_t i = 0; i < x.poses.size(); ++i) {
    EXPECT_EQ(x.poses[i].b.matrix(), y.poses[i].b.matrix());
    EXPECT_EQ(x.poses[i].a, y.poses[i].a);
  }
  opt.seed = 4;
  const auto z = plan_excitation(p, a0, b0, opt);
  ASSERT_TRUE(z.ok);
  EXPECT_GT((z.poses[0].b.translation() - x.poses[0].b.translation()).norm(), 1e-9);
}

TEST(Excitation, AbsoluteBoxIsRespected) {
  const auto p = nitinol();
  const Vec6 a0 = start_state(p);
  const Pose b0 = model(p, a0).tip;
  ExcitationOptions opt;
  opt.seed = 11;
  opt.box_min = b0.translation() - Vec3(0.01, 0.01, 0.01);
  opt.box_max = b0.translation() + Vec3(0.01, 0.01, 0.01);
  const auto plan = plan_excitation(p, a0, b0, opt);
  ASSERT_TRUE(plan.ok) << plan.error;
  for (const auto& pose : plan.poses) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_GE(pose.b.translation()(i), opt.box_min(i) - 1e-12);
      EXPECT_LE(pose.b.translation()(i), opt.box_max(i) + 1e-12);
    }
  }
}

TEST(Excitation, MeasuredPoseOffsetFromModelIsHandled) {
  // Nominal parameters 10 % off: Γ_nominal(a0) is not the measured b0; targets are relative to b0.
  const auto truth = nitinol();
  auto nominal = truth;
  nominal.c *= 1.1;
  nominal.L *= 0.95;
  const Vec6 a0 = start_state(truth);
  const Pose b0 = model(truth, a0).tip;
  ExcitationOptions opt;
  opt.seed = 5;
  const auto plan = plan_excitation(nominal, a0, b0, opt);
  ASSERT_TRUE(plan.ok) << plan.error;
  for (const auto& pose : plan.poses) {
    EXPECT_LE((pose.b.translation() - b0.translation()).norm(), opt.max_translation_m + 1e-12);
    EXPECT_TRUE(model(nominal, pose.a).stable);
  }
}

TEST(Excitation, RefusesUnstableOrSingularStartAndBadOptions) {
  const auto p = nitinol();
  // Straight wire under pure axial tension: singular set.
  const Vec6 straight = (Vec6() << 0, 0, 0, 1.0, 0, 0).finished();
  auto plan = plan_excitation(p, straight, model(p, straight).tip, ExcitationOptions{});
  EXPECT_FALSE(plan.ok);
  EXPECT_TRUE(plan.poses.empty());
  // Euler-buckled column: axial compression well past the first critical load 4π²c/L².
  const double F = 3.0 * 4.0 * std::numbers::pi * std::numbers::pi * p.c(2) / (p.L * p.L);
  const Vec6 buckled = (Vec6() << 0, 0, 1e-4, -F, 1e-3, 0).finished();
  const auto b = model(p, buckled);
  if (b.ok && !b.stable) {
    plan = plan_excitation(p, buckled, b.tip, ExcitationOptions{});
    EXPECT_FALSE(plan.ok);
  }
  ExcitationOptions bad;
  bad.poses = 0;
  const Vec6 a0 = start_state(p);
  plan = plan_excitation(p, a0, model(p, a0).tip, bad);
  EXPECT_FALSE(plan.ok);
  EXPECT_NE(plan.error.find("poses"), std::string::npos);
}

TEST(Excitation, TooTightLimitsFailCleanly) {
  const auto p = nitinol();
  const Vec6 a0 = start_state(p);
  ExcitationOptions opt;
  opt.min_base_distance_m = 10.0;  // every target is nearer the base than this
  opt.attempts_per_pose = 5;
  const auto plan = plan_excitation(p, a0, model(p, a0).tip, opt);
  EXPECT_FALSE(plan.ok);
  EXPECT_NE(plan.error.find("step 1"), std::string::npos);
}

}  // namespace
}  // namespace ftwire::identification
