// Collision checker vs closed-form geometry (capsule chain against sphere, box, cylinder).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ftwire/collision/checker.hpp"

namespace ftwire::collision {
namespace {

constexpr double kR = 0.001;   // wire radius, m
constexpr double kTol = 1e-5;  // FCL GJK distance tolerance is 1e-6; allow some slack

/// Straight wire from (0,0,0) to (len,0,0) with n points.
std::vector<Vec3> straight(double len = 1.0, int n = 51) {
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) p.emplace_back(len * i / (n - 1), 0.0, 0.0);
  return p;
}

Pose at(const Vec3& t, const Mat3& R = Mat3::Identity()) {
  Pose p = Pose::Identity();
  p.linear() = R;
  p.translation() = t;
  return p;
}

Scene one(const Obstacle& o) {
  Scene s;
  s.obstacles.push_back(o);
  return s;
}

/// Distance from point x to segment [a, b].
double point_segment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double t = std::clamp((x - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (x - (a + t * d)).norm();
}

TEST(Checker, CapsuleVsSphereSideClosedForm) {
  CollisionChecker c(one(Obstacle::sphere("s", 0.02, at({0.5, 0.1, 0.0}))), {kR, 0.0});
  const auto r = c.check(straight());
  EXPECT_FALSE(r.in_collision);
  EXPECT_NEAR(r.min_distance, 0.1 - 0.02 - kR, kTol);
  EXPECT_EQ(r.nearest.obstacle, 0);
  EXPECT_EQ(r.nearest.name, "s");
  // Witness points: on the wire's surface below the sphere, on the sphere's surface.
  EXPECT_NEAR((r.nearest.point_wire - Vec3(0.5, kR, 0.0)).norm(), 0.0, 1e-4);
  EXPECT_NEAR((r.nearest.point_obstacle - Vec3(0.5, 0.08, 0.0)).norm(), 0.0, 1e-4);
  EXPECT_NEAR((r.nearest.normal - Vec3(0.0, -1.0, 0.0)).norm(), 0.0, 1e-4);
  EXPECT_NEAR(c.min_distance(straight()), r.min_distance, 1e-12);
  EXPECT_FALSE(c.in_collision(straight()));
}

TEST(Checker, CapsuleVsSphereBeyondEndCap) {
  const Vec3 centre(1.1, 0.05, 0.0);
  CollisionChecker c(one(Obstacle::sphere("s", 0.02, at(centre))), {kR, 0.0});
  EXPECT_NEAR(c.min_distance(straight()), std::hypot(0.1, 0.05) - 0.02 - kR, kTol);
}

TEST(Checker, CapsuleVsBoxFaceAndRotatedEdge) {
  {
    CollisionChecker c(one(Obstacle::box("b", {0.1, 0.1, 0.1}, at({0.5, 0.2, 0.0}))), {kR, 0.0});
    EXPECT_NEAR(c.min_distance(straight()), 0.15 - kR, kTol);
  }
  {
    // Box rotated 45° about z: its edge at y = 0.2 − 0.05·√2 faces the wire.
    const Mat3 Rz = Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitZ()).toRotationMatrix();
    CollisionChecker c(one(Obstacle::box("b", {0.1, 0.1, 0.1}, at({0.5, 0.2, 0.0}, Rz))), {kR, 0.0});
    const auto r = c.check(straight());
    EXPECT_NEAR(r.min_distance, 0.2 - 0.05 * std::sqrt(2.0) - kR, kTol);
    EXPECT_NEAR(r.nearest.point_obstacle.y(), 0.2 - 0.05 * std::sqrt(2.0), 1e-4);
  }
  {
    // Box beyond the wire's end: corner (1.05, 0.05, ·) to the end point (1, 0, 0).
    CollisionChecker c(one(Obstacle::box("b", {0.1, 0.1, 0.1}, at({1.1, 0.1, 0.0}))), {kR, 0.0});
    EXPECT_NEAR(c.min_distance(straight()), std::hypot(0.05, 0.05) - kR, kTol);
  }
}

TEST(Checker, CapsuleVsCylinderAlongItsZ) {
  // Cylinder axis along base z through (0.5, 0.1): side distance.
  CollisionChecker c(one(Obstacle::cylinder("c", 0.02, 0.4, at({0.5, 0.1, 0.0}))), {kR, 0.0});
  EXPECT_NEAR(c.min_distance(straight()), 0.1 - 0.02 - kR, kTol);
  // Cylinder lying above the wire, its flat end facing it: cylinder z spans [0.05, 0.45].
  CollisionChecker d(one(Obstacle::cylinder("c", 0.02, 0.4, at({0.5, 0.0, 0.25}))), {kR, 0.0});
  EXPECT_NEAR(d.min_distance(straight()), 0.05 - kR, kTol);
}

TEST(Checker, PenetrationDepthAndNormal) {
  // Sphere centre 10 mm above the wire's axis, radius 20 mm: overlaps by 20 + 1 − 10 = 11 mm.
  CollisionChecker c(one(Obstacle::sphere("s", 0.02, at({0.5, 0.01, 0.0}))), {kR, 0.0});
  const auto r = c.check(straight());
  ASSERT_TRUE(r.in_collision);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].obstacle, 0);
  EXPECT_NEAR(r.min_distance, -0.011, 1e-4);
  EXPECT_LT(r.nearest.normal.y(), -0.99);  // pushes the wire towards −y
  EXPECT_TRUE(c.in_collision(straight()));
}

TEST(Checker, MarginTurnsClearanceIntoCollision) {
  const Scene s = one(Obstacle::box("b", {0.1, 0.1, 0.1}, at({0.5, 0.2, 0.0})));
  const double clearance = 0.15 - kR;
  CollisionChecker below(s, {kR, clearance - 1e-3});
  CollisionChecker above(s, {kR, clearance + 1e-3});
  EXPECT_FALSE(below.in_collision(straight()));
  EXPECT_TRUE(above.in_collision(straight()));
  const auto r = above.check(straight());
  EXPECT_TRUE(r.in_collision);
  // The distance reported excludes the margin: still the geometric clearance.
  EXPECT_NEAR(r.min_distance, clearance, kTol);
  EXPECT_NEAR(below.min_distance(straight()), clearance, kTol);
}

TEST(Checker, ReportsWhichObstacle) {
  Scene s;
  s.obstacles.push_back(Obstacle::sphere("far", 0.02, at({0.5, 0.3, 0.0})));
  s.obstacles.push_back(Obstacle::box("hit", {0.05, 0.05, 0.05}, at({0.3, 0.0, 0.02})));
  s.obstacles.push_back(Obstacle::cylinder("near", 0.01, 0.2, at({0.8, 0.03, 0.0})));
  CollisionChecker c(s, {kR, 0.0});
  const auto r = c.check(straight());
  ASSERT_TRUE(r.in_collision);
  ASSERT_EQ(r.contacts.size(), 1u);
  EXPECT_EQ(r.contacts[0].obstacle, 1);
  EXPECT_EQ(r.contacts[0].name, "hit");
  EXPECT_NEAR(r.min_distance, -(0.025 - 0.02 + kR), 1e-4);  // box bottom at z = −0.005
  // Removing the hit leaves the cylinder nearest: 0.03 − 0.01 − r.
  s.obstacles.erase(s.obstacles.begin() + 1);
  CollisionChecker d(s, {kR, 0.0});
  const auto q = d.check(straight());
  EXPECT_FALSE(q.in_collision);
  EXPECT_EQ(q.nearest.name, "near");
  EXPECT_NEAR(q.min_distance, 0.03 - 0.01 - kR, kTol);
}

TEST(Checker, InscribedPolygonAroundSphereClosedForm) {
  // Half circle of radius ρ with n points around a sphere at its centre: chords are at
  // distance ρ·cos(Δθ/2) from the centre, Δθ = π/(n−1).
  const double rho = 0.2;
  const int n = 41;
  std::vector<Vec3> p;
  for (int i = 0; i < n; ++i) {
    const double th = std::numbers::pi * i / (n - 1);
    p.emplace_back(rho * std::sin(th), rho - rho * std::cos(th), 0.0);
  }
  CollisionChecker c(one(Obstacle::sphere("s", 0.05, at({0.0, rho, 0.0}))), {kR, 0.0});
  const double dth = std::numbers::pi / (n - 1);
  EXPECT_NEAR(c.min_distance(p), rho * std::cos(dth / 2) - 0.05 - kR, kTol);
}

TEST(Checker, RandomSpheresMatchBruteForceAndFastPathAgrees) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int collisions = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Scene s;
    for (int k = 0; k < 3; ++k) {
      std::string name = "s";  // (not "s" + to_string: GCC 12 -Wrestrict false positive)
      name += std::to_string(k);
      s.obstacles.push_back(Obstacle::sphere(name, 0.01 + 0.05 * (u(rng) + 0.3),
                                             at({0.5 + u(rng), u(rng) * 0.2, u(rng) * 0.2})));
    }
    // A bent wire: parabola in the xy plane, varying point counts (the capsule pool is reused).
    const double bend = u(rng);
    std::vector<Vec3> p;
    const int n = 20 + trial % 30;
    for (int i = 0; i < n; ++i) {
      const double x = static_cast<double>(i) / (n - 1);
      p.emplace_back(x, bend * x * x, 0.0);
    }
    const double margin = 0.005;
    CollisionChecker c(s, {kR, margin});
    double expect = 1e9;
    for (const auto& o : s.obstacles) {
      for (int i = 0; i + 1 < n; ++i) {
        expect = std::min(expect, point_segment(o.pose.translation(), p[i], p[i + 1]) - o.radius - kR);
      }
    }
    const auto r = c.check(p);
    // Sphere–capsule is closed form in FCL, penetration depth included.
    EXPECT_NEAR(r.min_distance, expect, kTol) << trial;
    EXPECT_EQ(r.in_collision, expect < margin) << trial;
    EXPECT_EQ(c.in_collision(p), r.in_collision) << trial;
    collisions += r.in_collision ? 1 : 0;
  }
  EXPECT_GT(collisions, 20);  // both branches exercised
  EXPECT_LT(collisions, 180);
}

TEST(Checker, TipGripperMovesWithB) {
  Scene s;
  s.obstacles.push_back(Obstacle::box("wall", {0.02, 0.4, 0.4}, at({1.1, 0.0, 0.0})));
  GripperShape g;
  g.attach = Attachment::kTip;
  g.shape = Obstacle::box("fingers", {0.06, 0.04, 0.04}, at({0.03, 0.0, 0.0}));  // ahead of b
  s.grippers.push_back(g);
  CollisionChecker c(s, {kR, 0.0});
  const auto wire = straight(1.0);
  // b at the wire's end: fingers span x ∈ [1.0, 1.06], wall starts at 1.09 → 30 mm clearance.
  const auto r = c.check(wire, at({1.0, 0.0, 0.0}));
  EXPECT_FALSE(r.in_collision);
  EXPECT_NEAR(r.min_distance, 0.03, kTol);
  EXPECT_EQ(r.nearest.gripper, 0);
  EXPECT_EQ(r.nearest.obstacle, 0);
  EXPECT_EQ(r.nearest.segment, -1);
  // The wire itself is 90 − 1 mm away; a b further ahead pushes the fingers into the wall.
  EXPECT_TRUE(c.in_collision(wire, at({1.05, 0.0, 0.0})));
  // The wire does not collide with its own gripper near its end (exclusion), but does with the
  // base gripper if it loops back.
  Scene s2;
  GripperShape base;
  base.attach = Attachment::kBase;
  base.shape = Obstacle::box("base", {0.04, 0.04, 0.04}, at({-0.02, 0.0, 0.0}));
  s2.grippers.push_back(base);
  CollisionChecker c2(s2, {kR, 0.0});
  EXPECT_FALSE(c2.in_collision(wire));
  std::vector<Vec3> loop;
  for (int i = 0; i < 60; ++i) {
    const double th = 2.0 * std::numbers::pi * i / 59;  // full circle back to the base
    loop.emplace_back(0.1 * std::sin(th), 0.1 - 0.1 * std::cos(th), 0.0);
  }
  EXPECT_TRUE(c2.in_collision(loop));
}

TEST(Checker, EmptySceneAndDegenerateInput) {
  CollisionChecker c(Scene{}, {kR, 0.01});
  EXPECT_FALSE(c.in_collision(straight()));
  EXPECT_TRUE(std::isinf(c.min_distance(straight())));
  EXPECT_FALSE(c.in_collision({}));
  CollisionChecker d(one(Obstacle::sphere("s", 0.02, at({0.5, 0.1, 0.0}))), {kR, 0.0});
  EXPECT_TRUE(std::isinf(d.min_distance({Vec3::Zero()})));  // a single point has no segment
  EXPECT_THROW(CollisionChecker(one(Obstacle::sphere("bad", -1.0)), {kR, 0.0}), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(Scene{}, {kR, -0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace ftwire::collision
