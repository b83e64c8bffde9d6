/// Motion capture and arm models: statistics against configuration, speed bounds, refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/arm.hpp"
#include "ftwire/sim/mocap.hpp"
#include "ftwire/sim/rng.hpp"

namespace ftwire::sim {
namespace {

std::vector<Vec3> straight(double L, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(L * i / (n - 1), 0.0, 0.0);
  return p;
}

TEST(Mocap, NoiseOcclusionAndOrder) {
  MocapConfig cfg;
  cfg.shuffle = false;
  cfg.occlusion_probability = 0.0;
  Mocap m(cfg, 3);
  const auto shape = straight(0.8, 41);
  Pose base = Pose::Identity();
  base.translation() = Vec3(0, 0, 1);
  const auto truth = m.true_markers(shape);
  ASSERT_EQ(truth.size(), 11u);
  EXPECT_NEAR(truth[5](0), 0.4, 1e-15);  // fixed arc lengths k·L/10
  double sq = 0.0;
  Vec3 mean = Vec3::Zero();
  const int frames = 5000;
  for (int f = 0; f < frames; ++f) {
    const MarkerFrame fr = m.sample(shape, base, f);
    ASSERT_EQ(fr.points.size(), 11u);
    for (std::size_t k = 0; k < 11; ++k) {
      const Vec3 e = fr.points[k] - base * truth[k];
      mean += e;
      sq += e.squaredNorm();
    }
  }
  const double n = frames * 11.0 * 3.0;
  EXPECT_NEAR(std::sqrt(sq / n), 0.0002, 0.0002 * 0.02);
  EXPECT_LT(mean.norm() / (frames * 11.0), 5 * 0.0002 / std::sqrt(frames * 11.0));

  MocapConfig occ;
  occ.occlusion_probability = 0.1;
  occ.noise_std = 0.0;
  Mocap mo(occ, 4);
  int seen = 0, reordered = 0;
  for (int f = 0; f < 4000; ++f) {
    const MarkerFrame fr = mo.sample(shape, Pose::Identity(), f);
    seen += static_cast<int>(fr.points.size());
    // Unordered: the x coordinates are not sorted in general; each point is a true marker.
    if (!std::is_sorted(fr.points.begin(), fr.points.end(),
                        [](const Vec3& x, const Vec3& y) { return x(0) < y(0); }))
      ++reordered;
    for (const Vec3& p : fr.points) {
      const double k = p(0) / 0.08;
      EXPECT_NEAR(k, std::round(k), 1e-9);
    }
  }
  const double expect = 4000 * 11 * 0.9;
  EXPECT_NEAR(seen, expect, 5 * std::sqrt(4000 * 11 * 0.09));
  EXPECT_GT(reordered, 3900);
}

ArmConfig quiet_arm() {
  ArmConfig c;
  c.position_noise_std = 0.0;
  c.rotation_noise_std = 0.0;
  return c;
}

TEST(Arm, SpeedIsBoundedAndTheGoalIsReached) {
  ArmConfig cfg = quiet_arm();
  cfg.max_linear_speed = 0.04;
  cfg.max_angular_speed = 0.3;
  Pose b0 = Pose::Identity();
  b0.translation() = Vec3(0.4, 0, 0);
  Arm arm(cfg, b0, Pose::Identity(), 0.82, 1);
  Pose goal = Pose::Identity();
  goal.translation() = Vec3(0.5, 0.1, 0.05);
  goal.linear() = Eigen::AngleAxisd(0.8, Vec3(0, 1, 1).normalized()).toRotationMatrix();
  ASSERT_TRUE(arm.command(goal).accepted);
  Pose prev = b0;
  const double dt = 0.01;
  int steps = 0;
  while (arm.state().moving && steps < 10000) {
    const Pose b = arm.advance(dt);
    EXPECT_LE((b.translation() - prev.translation()).norm(), cfg.max_linear_speed * dt * (1 + 1e-9));
    EXPECT_LE(geometry::log_so3(prev.linear().transpose() * b.linear()).norm(),
              cfg.max_angular_speed * dt * (1 + 1e-6));
    prev = b;
    ++steps;
  }
  EXPECT_TRUE(arm.state().b.isApprox(goal, 1e-12));
  // Duration set by the slower of the two limits: rotation 0.8/0.3 = 2.67 s vs 0.15/0.04 = 3.75 s.
  const double lin = (goal.translation() - b0.translation()).norm() / cfg.max_linear_speed;
  EXPECT_NEAR(steps * dt, std::max(lin, 0.8 / 0.3), dt);
}

TEST(Arm, HaltStopsWhereTheGripperIsWithoutANewNoiseDraw) {
  ArmConfig cfg;  // 10 mm / 3° noise: a hold that drew noise would move the gripper
  cfg.max_linear_speed = 0.05;
  Pose b0 = Pose::Identity();
  b0.translation() = Vec3(0.4, 0, 0);
  Arm arm(cfg, b0, Pose::Identity(), 0.82, 3);
  Pose goal = b0;
  goal.translation() += Vec3(0.0, 0.02, 0.0);
  ASSERT_TRUE(arm.command(goal).accepted);
  for (int k = 0; k < 10; ++k) arm.advance(0.01);  // 0.1 s of a ≈ 0.4 s motion
  ASSERT_TRUE(arm.state().moving);
  const Pose mid = arm.state().b;
  EXPECT_GT((mid.translation() - b0.translation()).norm(), 1e-3);  // it did move
  arm.halt();
  EXPECT_FALSE(arm.state().moving);
  for (int k = 0; k < 100; ++k) EXPECT_TRUE(arm.advance(0.01).isApprox(mid, 0.0));
  EXPECT_TRUE(arm.state().target.isApprox(mid, 0.0));
  // Not a block: the next command moves again.
  ASSERT_TRUE(arm.command(goal).accepted);
  EXPECT_TRUE(arm.state().moving);
  arm.advance(0.01);
  EXPECT_FALSE(arm.state().b.isApprox(mid, 1e-9));
}

TEST(Arm, PositioningNoiseMatchesTheConfig) {
  ArmConfig cfg;  // defaults: 10 mm, 3°
  Pose base = Pose::Identity();
  base.translation() = Vec3(0, 0, 1);
  Pose target = Pose::Identity();
  target.translation() = Vec3(0.4, 0.0, 0.0);
  Arm arm(cfg, target, base, 0.82, 9);
  Vec3 sp = Vec3::Zero(), sr = Vec3::Zero(), mp = Vec3::Zero();
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const CommandResult r = arm.command(target);
    ASSERT_TRUE(r.accepted);
    const Pose gw = base * r.goal, tw = base * target;
    const Vec3 dp = gw.translation() - tw.translation();
    const Vec3 dr = geometry::log_so3(gw.linear() * tw.linear().transpose());
    mp += dp;
    sp += dp.cwiseAbs2();
    sr += dr.cwiseAbs2();
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sp(i) / n), 0.010, 0.010 * 0.05);
    EXPECT_NEAR(std::sqrt(sr(i) / n), cfg.rotation_noise_std, cfg.rotation_noise_std * 0.05);
    EXPECT_NEAR(mp(i) / n, 0.0, 5 * 0.010 / std::sqrt(n));
  }
  // Zero noise: the goal is the target.
  Arm exact(quiet_arm(), target, base, 0.82, 9);
  Pose t2 = target;
  t2.translation() = Vec3(0.3, 0.1, 0.0);
  EXPECT_TRUE(exact.command(t2).goal.isApprox(t2, 1e-15));
}

/// World-frame displacement (dp, dr) of the goal the arm drives to from the target.
std::pair<Vec3, Vec3> goal_error(Arm& arm, const Pose& base, const Pose& target) {
  const CommandResult r = arm.command(target);
  EXPECT_TRUE(r.accepted) << r.reason;
  const Pose gw = base * r.goal, tw = base * target;
  return {gw.translation() - tw.translation(), geometry::log_so3(gw.linear() * tw.linear().transpose())};
}

TEST(Arm, PoseFieldNoiseIsRepeatableSmoothAndHasTheConfiguredSpread) {
  ArmConfig cfg;  // 10 mm, 3°
  cfg.noise_model = ArmNoiseModel::kPoseField;
  Pose base = Pose::Identity();
  base.translation() = Vec3(0, 0, 1);
  Pose target = Pose::Identity();
  target.translation() = Vec3(0.4, 0.1, 0.0);
  Arm arm(cfg, target, base, 0.82, 9);
  // Repeatable: the same pose gets the same error, unlike per_command.
  const auto e1 = goal_error(arm, base, target);
  const auto e2 = goal_error(arm, base, target);
  EXPECT_LT((e1.first - e2.first).norm(), 1e-12);
  EXPECT_LT((e1.second - e2.second).norm(), 1e-12);
  // Smooth: 1 mm away (ℓ_p = 0.1 m) the error changes by ≈ σ·|δx|/ℓ ≈ 0.1 mm per axis, ≪ σ.
  Pose near = target;
  near.translation() += Vec3(0.001, 0.0, 0.0);
  const auto e3 = goal_error(arm, base, near);
  EXPECT_LT((e3.first - e1.first).norm(), 0.01 * 0.010 * std::sqrt(3.0) * 5);
  // Spread over poses far apart (≫ ℓ): RMS per component ≈ σ (64 features: within 25 %), mean ≈ 0.
  Vec3 sp = Vec3::Zero(), sr = Vec3::Zero(), mp = Vec3::Zero();
  const int n = 2000;
  Rng rng(5, 1);
  for (int k = 0; k < n; ++k) {
    Pose t = Pose::Identity();
    t.translation() = Vec3(0.2 + 0.4 * rng.uniform(), -0.3 + 0.6 * rng.uniform(), -0.3 + 0.6 * rng.uniform());
    t.linear() = geometry::exp_so3(Vec3(rng.normal(0, 0.8), rng.normal(0, 0.8), rng.normal(0, 0.8)));
    const auto e = goal_error(arm, base, t);
    mp += e.first;
    sp += e.first.cwiseAbs2();
    sr += e.second.cwiseAbs2();
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(sp(i) / n), 0.010, 0.010 * 0.25) << "axis " << i;
    EXPECT_NEAR(std::sqrt(sr(i) / n), cfg.rotation_noise_std, cfg.rotation_noise_std * 0.25) << "axis " << i;
    EXPECT_NEAR(mp(i) / n, 0.0, 0.3 * 0.010);
  }
  // per_command: the same pose twice gets two different errors.
  Arm fresh(ArmConfig{}, target, base, 0.82, 9);
  EXPECT_GT((goal_error(fresh, base, target).first - goal_error(fresh, base, target).first).norm(), 1e-6);
  // Bad correlation lengths are refused.
  cfg.noise_correlation_m = 0.0;
  EXPECT_TRUE(cfg.validate().has_value());
}

TEST(Arm, WorkspaceAndReachAreRefusedWithAReason) {
  ArmConfig cfg = quiet_arm();
  cfg.workspace_min = Vec3(-1, -1, 0.5);
  cfg.workspace_max = Vec3(1, 1, 2);
  Pose base = Pose::Identity();
  base.translation() = Vec3(0, 0, 1);
  Arm arm(cfg, Pose::Identity(), base, 0.82, 1);
  Pose low = Pose::Identity();
  low.translation() = Vec3(0.2, 0, -0.6);  // world z = 0.4 < 0.5
  const CommandResult r = arm.command(low);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("workspace"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("z"), std::string::npos) << r.reason;
  Pose far = Pose::Identity();
  far.translation() = Vec3(0.81, 0, 0);
  const CommandResult f = arm.command(far);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("reach"), std::string::npos) << f.reason;
  Pose bad = Pose::Identity();
  bad.linear() *= 2.0;
  EXPECT_FALSE(arm.command(bad).accepted);
}

}  // namespace
}  // namespace ftwire::sim
