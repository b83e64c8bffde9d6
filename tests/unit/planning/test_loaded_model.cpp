// Gravity-loaded planning model: weightless limit, tip = the heavy wire's equilibrium (checked by
// the equilibrium solver from a perturbed seed), sag direction, bad input, and a narrow-passage
// plan whose waypoints are re-validated with the adaptive CVODE integration of the loaded rod and
// a fresh FCL checker.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common.hpp"
#include "ftwire/collision/checker.hpp"
#include "ftwire/planning/heavy_problem.hpp"
#include "ftwire/planning/model.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::planning {
namespace {

using test::from_hat;
using test::hat;
using test::scene_path;

constexpr double kRhoA = 0.0203;  // 2 mm Nitinol, kg/m
const Vec3 kDown(0.0, 0.0, -9.80665);

/// The loaded rod through CVODE (adaptive, rtol 1e-10): an integration independent of the
/// model's fixed-step path.
rod::ForwardResult reference(const rod::WireParams& p, const Vec6& a, int points) {
  rod::ForwardOptions o;
  o.points = points;
  o.integrator = rod::Integrator::kCvode;
  o.rtol = 1e-10;
  o.self_intersection = false;
  o.load = rod::weight(kRhoA, kDown);
  return rod::forward(p, a, o);
}

TEST(LoadedModel, WeightlessIsTheRodModel) {
  const Problem p = test::load_scene("narrow_passage");
  const auto rod_model = make_rod_model(p.wire, 30);
  for (const auto& model : {make_loaded_rod_model(p.wire, 0.0, kDown, 30),
                            make_loaded_rod_model(p.wire, kRhoA, Vec3::Zero(), 30)}) {
    for (const Vec6& x : {hat(0, 0, 2.5, 0, 0, 0), hat(0.3, -1, 1.5, -2, 1, 0.5)}) {
      const Vec6 a = from_hat(p, x);
      const auto s = model->evaluate(a);
      const auto r = rod_model->evaluate(a);
      ASSERT_TRUE(s.ok && r.ok);
      EXPECT_LT((s.tip.matrix() - r.tip.matrix()).norm(), 1e-12);
      EXPECT_EQ(s.stable, r.stable);
      EXPECT_LT((s.points.back() - r.points.back()).norm(), 1e-12);
    }
  }
}

TEST(LoadedModel, TipIsTheHeavyWiresEquilibrium) {
  const Problem p = test::load_scene("narrow_passage");
  const auto model = make_loaded_rod_model(p.wire, kRhoA, kDown, 41);
  for (const Vec6& x :
       {hat(0, 0, 2.5, 0, 0, 0), hat(0.2, -0.5, 1.5, -1, 1, 0.5), hat(0, 0.3, 0.5, 2, 0, 1)}) {
    const Vec6 a = from_hat(p, x);
    const auto s = model->evaluate(a);
    ASSERT_TRUE(s.ok) << s.error;
    ASSERT_EQ(s.points.size(), 41u);
    EXPECT_LT(s.points.front().norm(), 1e-12);
    EXPECT_LT((s.points.back() - s.tip.translation()).norm(), 1e-9);
    // Newton on the tip pose from a seed 5 % off must come back to a: the model's b is the
    // equilibrium pose of the heavy wire for a.
    rod::ShootOptions so;
    so.forward.load = rod::weight(kRhoA, kDown);
    const auto e = rod::shoot(p.wire, s.tip, a * 1.05, so);
    ASSERT_TRUE(e.converged) << e.error;
    EXPECT_LT(rod::distance(p.wire, e.a, a), 1e-6);
    EXPECT_EQ(e.stable, s.stable);
    EXPECT_LT((reference(p.wire, a, 2).tip.translation() - s.tip.translation()).norm(), 1e-6);
  }
}

TEST(LoadedModel, TheWireSagsAlongGravity) {
  const Problem p = test::load_scene("narrow_passage");
  const Vec6 a = from_hat(p, hat(0, 0, 2.5, 0, 0, 0));  // a planar arc in the base x–y plane
  for (const double sign : {-1.0, 1.0}) {
    const auto s = make_loaded_rod_model(p.wire, kRhoA, sign * Vec3(0, 0, 9.80665), 41)->evaluate(a);
    ASSERT_TRUE(s.ok) << s.error;
    double z_sum = 0.0;
    for (const auto& q : s.points) z_sum += q.z();
    // Weightless: z ≡ 0. Heavy: the whole wire bends towards g (by centimetres for γ ≈ 2).
    EXPECT_GT(sign * z_sum / static_cast<double>(s.points.size()), 0.005) << sign;
  }
}

TEST(LoadedModel, BadParametersThrow) {
  const Problem p = test::load_scene("narrow_passage");
  EXPECT_THROW((void)make_loaded_rod_model(p.wire, -0.01, kDown), std::invalid_argument);
  EXPECT_THROW((void)make_loaded_rod_model(p.wire, kRhoA, Vec3(NAN, 0, 0)), std::invalid_argument);
  rod::WireParams bad = p.wire;
  bad.L = -1.0;
  EXPECT_THROW((void)make_loaded_rod_model(bad, kRhoA, kDown), std::invalid_argument);
  const auto s = make_loaded_rod_model(p.wire, kRhoA, kDown)->evaluate(Vec6::Constant(NAN));
  EXPECT_FALSE(s.ok);
}

TEST(HeavyProblem, RescaledKeepsNormalisedStartAndGoalAndBadInputIsRefused) {
  const Problem p = test::load_scene("narrow_passage");
  rod::WireParams stiff = p.wire;
  stiff.c = p.wire.c * 5.0;
  stiff.L = 0.9;
  const Problem q = rescaled_problem(p, stiff);
  EXPECT_LT((rod::normalise(stiff, q.start) - rod::normalise(p.wire, p.start)).norm(), 1e-12);
  EXPECT_LT((rod::normalise(stiff, q.goal) - rod::normalise(p.wire, p.goal)).norm(), 1e-12);
  EXPECT_NEAR(q.start(2), 5.0 * p.start(2) * 0.82 / 0.9, 1e-12);  // τ = τ̂·c2/L
  EXPECT_EQ(q.wire.L, 0.9);
  // Weightless: start and goal unchanged, poses given.
  const HeavyProblem w = heavy_problem(p, 0.0, kDown);
  ASSERT_TRUE(w.ok) << w.error;
  EXPECT_EQ(w.problem.start, p.start);
  EXPECT_GT(w.b_goal.translation().x(), 0.5);
  EXPECT_FALSE(heavy_problem(p, -1.0, kDown).ok);
  // An unstable start (Euler buckling) is refused with a reason.
  Problem buckled = p;
  const double F = 1.3 * 4.0 * M_PI * M_PI * p.wire.c(2) / (p.wire.L * p.wire.L);
  buckled.start = (Vec6() << 0, 0, 1e-4, -F, 0, 0).finished();
  const HeavyProblem b = heavy_problem(buckled, kRhoA, kDown);
  EXPECT_FALSE(b.ok);
  EXPECT_NE(b.error.find("start"), std::string::npos) << b.error;
}

TEST(LoadedModel, NarrowPassagePlanIsCollisionFreeForTheHeavyWire) {
  Problem p = test::load_scene("narrow_passage");
  // Start and goal: the heavy wire's equilibria at the weightless start and goal poses.
  const HeavyProblem hp = heavy_problem(p, kRhoA, kDown);
  ASSERT_TRUE(hp.ok) << hp.error;
  for (const auto& [a, b] :
       {std::pair{hp.problem.start, hp.b_start}, std::pair{hp.problem.goal, hp.b_goal}}) {
    // The heavy start/goal hold the gripper where the weightless ones do (the loaded tip of a is b).
    const auto tip = reference(p.wire, a, 2).tip;
    EXPECT_LT((tip.translation() - b.translation()).norm(), 1e-6);
  }
  EXPECT_GT(rod::distance(p.wire, hp.problem.start, p.start), 0.1) << "gravity must change the wrench";
  p = hp.problem;
  WirePlanner planner(make_loaded_rod_model(p.wire, kRhoA, kDown, 50), p.scene, p.config);
  PlanRequest q;
  q.start = p.start;
  q.goal = GoalSpec::from_wrench(p.goal);
  const auto r = planner.plan(q);
  ASSERT_TRUE(r.ok()) << r.reason;
  collision::CollisionChecker fcl(p.scene, {p.wire.radius, p.config.collision_margin});
  for (std::size_t k = 0; k < r.waypoints.size(); ++k) {
    const auto& wp = r.waypoints[k];
    const auto rr = reference(p.wire, wp.a, 50);
    ASSERT_TRUE(rr.ok) << k;
    EXPECT_TRUE(rr.stable) << "waypoint " << k;
    EXPECT_FALSE(fcl.in_collision(rr.points, rr.tip)) << "waypoint " << k;
    EXPECT_LT((wp.b.translation() - rr.tip.translation()).norm(), 1e-5) << k;
  }
  EXPECT_LT(rod::distance(p.wire, r.waypoints.back().a, p.goal), p.config.goal_tolerance + 1e-9);
}

}  // namespace
}  // namespace ftwire::planning
