// Planner: success on both scenes, every waypoint re-validated independently, clear failures.
#include <gtest/gtest.h>

#include <chrono>

#include "common.hpp"
#include "ftwire/collision/checker.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::planning {
namespace {

using test::scene_path;

/// Independent re-validation: the rod model and a fresh FCL checker, not the planner's objects.
void expect_path_valid(const Problem& p, const PlanResult& r, double resolution) {
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_GE(r.waypoints.size(), 2u);
  collision::CollisionChecker fcl(p.scene, {p.wire.radius, p.config.collision_margin});
  rod::ForwardOptions opt;
  opt.points = 50;
  for (std::size_t k = 0; k < r.waypoints.size(); ++k) {
    const auto& w = r.waypoints[k];
    const auto f = rod::forward(p.wire, w.a, opt);
    ASSERT_TRUE(f.ok) << k;
    EXPECT_TRUE(f.stable) << "waypoint " << k;
    EXPECT_FALSE(f.singular) << "waypoint " << k;
    EXPECT_FALSE(f.self_intersecting) << "waypoint " << k;
    EXPECT_FALSE(fcl.in_collision(f.points, f.tip)) << "waypoint " << k;
    EXPECT_GE(w.clearance, p.config.collision_margin) << "waypoint " << k;
    EXPECT_TRUE(p.config.workspace.contains(f.tip.translation())) << "waypoint " << k;
    // The predicted b and shape are the model's.
    EXPECT_LT((w.b.matrix() - f.tip.matrix()).norm(), 1e-9) << k;
    ASSERT_EQ(w.shape.size(), f.points.size());
    EXPECT_LT((w.shape.back() - f.points.back()).norm(), 1e-12);
    if (k > 0) {  // dense waypoints: consecutive ones at most one resolution apart
      EXPECT_LE(rod::distance(p.wire, r.waypoints[k - 1].a, w.a), resolution * (1 + 1e-9)) << k;
    }
  }
  EXPECT_LT(rod::distance(p.wire, r.waypoints.front().a, p.start), 1e-9);
  EXPECT_LT(rod::distance(p.wire, r.waypoints.back().a, p.goal), p.config.goal_tolerance + 1e-9);
}

PlanRequest request(const Problem& p, const std::string& planner = "") {
  PlanRequest q;
  q.start = p.start;
  q.goal = GoalSpec::from_wrench(p.goal);
  q.planner = planner;
  return q;
}

TEST(Planner, OpenSceneRrtStarPathIsValid) {
  const Problem p = test::load_scene("open");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  const auto r = planner.plan(request(p));
  expect_path_valid(p, r, p.config.motion_resolution);
  EXPECT_EQ(r.planner, "RRTstar");
  EXPECT_LT(r.planning_time, p.config.time_limit + 0.5);
  // Path length is at least the straight-line distance in the normalised metric.
  EXPECT_GE(r.path_length, rod::distance(p.wire, p.start, p.goal) - 1e-9);
  EXPECT_GT(r.validity_checks, 0);
}

TEST(Planner, NarrowPassageRrtConnectPathIsValid) {
  const Problem p = test::load_scene("narrow_passage");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  const auto r = planner.plan(request(p, "RRTConnect"));
  expect_path_valid(p, r, p.config.motion_resolution);
  // The straight line collides, so the path is longer than it.
  EXPECT_GT(r.path_length, 1.05 * rod::distance(p.wire, p.start, p.goal));
}

TEST(Planner, NarrowPassageDefaultRrtStarPathIsValid) {
  // The default planner: RRT* seeded with RRTConnect's first path, then refined by RRT*.
  const Problem p = test::load_scene("narrow_passage");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  const auto r = planner.plan(request(p));
  expect_path_valid(p, r, p.config.motion_resolution);
  EXPECT_EQ(r.planner, "RRTstar");
  EXPECT_LT(r.planning_time, p.config.time_limit + 0.5);
  EXPECT_GT(r.path_length, 1.05 * rod::distance(p.wire, p.start, p.goal));
  // The validity cache: waypoints reuse the planner's verdicts instead of re-running the model.
  EXPECT_LT(r.model_evaluations, r.validity_checks);
}

TEST(Planner, PlainRrtStarStillAvailable) {
  Problem p = test::load_scene("open");
  p.config.seed_rrtstar = false;
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  const auto r = planner.plan(request(p));
  expect_path_valid(p, r, p.config.motion_resolution);
}

TEST(Planner, NWaypointsAreRevalidated) {
  Problem p = test::load_scene("open");
  p.config.waypoints = 12;
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  const auto r = planner.plan(request(p, "RRTConnect"));
  ASSERT_TRUE(r.ok()) << r.reason;
  // 12 uniform waypoints, or the dense fallback if one of them failed re-validation.
  EXPECT_TRUE(r.waypoints.size() == 12u || r.waypoints.size() > 12u);
  expect_path_valid(p, r, 1e9);
}

TEST(Planner, InvalidGoalFailsAtOnceWithReason) {
  const Problem p = test::load_scene("narrow_passage");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  PlanRequest q = request(p);
  q.goal =
      GoalSpec::from_wrench((Vec6() << 0, 0, 1.5 * p.wire.c(2), 0, 0, 0).finished());  // through post_left
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = planner.plan(q);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, PlanStatus::kInvalidGoal);
  EXPECT_NE(r.reason.find("goal collision"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("post_left"), std::string::npos) << r.reason;
  EXPECT_LT(dt, 0.5);
  EXPECT_EQ(r.planning_time, 0.0);
  // Singular goal.
  q.goal = GoalSpec::from_wrench((Vec6() << 0, 0, 0, 1.0, 0, 0).finished());
  const auto s = planner.plan(q);
  EXPECT_EQ(s.status, PlanStatus::kInvalidGoal);
  EXPECT_NE(s.reason.find("singular"), std::string::npos) << s.reason;
}

TEST(Planner, InvalidStartAndBadRequest) {
  const Problem p = test::load_scene("narrow_passage");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  PlanRequest q = request(p);
  q.start = (Vec6() << 0, 0, -1.5 * p.wire.c(2), 0, 0, 0).finished();  // through post_right
  const auto r = planner.plan(q);
  EXPECT_EQ(r.status, PlanStatus::kInvalidStart);
  EXPECT_NE(r.reason.find("post_right"), std::string::npos) << r.reason;
  const auto b = planner.plan(request(p, "AStar"));
  EXPECT_EQ(b.status, PlanStatus::kBadRequest);
  EXPECT_NE(b.reason.find("unknown planner 'AStar'"), std::string::npos) << b.reason;
}

TEST(Planner, GoalShapeIsFittedOrRefusedClearly) {
  const Problem p = test::load_scene("open");
  auto model = make_rod_model(p.wire, 50);
  const auto goal_shape = model->evaluate(p.goal).points;
  const ResolvedGoal g = resolve_goal(GoalSpec::from_shape(goal_shape), *model);
#ifdef FTWIRE_ROD_HAS_SHAPE_FIT
  ASSERT_TRUE(g.ok) << g.error;
  EXPECT_LT(g.fit_rms, 1e-4);
  // The scene's goal is a planar circular arc: its centreline alone does not fix the wrench (a
  // twisted wire with a transverse force has the same centreline), so check the shape, not a.
  const auto fitted = model->evaluate(g.a).points;
  ASSERT_EQ(fitted.size(), goal_shape.size());
  for (std::size_t k = 0; k < fitted.size(); ++k) EXPECT_LT((fitted[k] - goal_shape[k]).norm(), 1e-4) << k;
  // A generic (non-planar) shape fixes the wrench.
  const Vec6 a_generic = test::from_hat(p, test::hat(0.2, -0.5, 1.5, -1.0, 1.0, 0.5));
  const ResolvedGoal h = resolve_goal(GoalSpec::from_shape(model->evaluate(a_generic).points), *model);
  ASSERT_TRUE(h.ok) << h.error;
  EXPECT_LT(rod::distance(p.wire, h.a, a_generic), 1e-2);
#else
  EXPECT_FALSE(g.ok);
  EXPECT_NE(g.error.find("goal shape fit failed"), std::string::npos) << g.error;
#endif
  const ResolvedGoal bad = resolve_goal(GoalSpec::from_shape({Vec3::Zero()}), *model);
  EXPECT_FALSE(bad.ok);
  EXPECT_NE(bad.error.find("at least 3 points"), std::string::npos);
}

TEST(Planner, PlannersSelectableByName) {
  const Problem p = test::load_scene("open");
  for (const std::string name : {"RRTConnect", "PRMstar", "BITstar"}) {
    PlannerConfig cfg = p.config;
    cfg.time_limit = 3.0 * test::time_scale();
    WirePlanner planner(make_rod_model(p.wire, 50), p.scene, cfg);
    const auto r = planner.plan(request(p, name));
    EXPECT_EQ(r.planner, name);
    EXPECT_TRUE(r.ok()) << name << ": " << r.reason;
  }
}

}  // namespace
}  // namespace ftwire::planning
