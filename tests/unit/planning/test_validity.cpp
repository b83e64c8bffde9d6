// Validity checker and motion validator cases on the narrow-passage scene.
#include <gtest/gtest.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "common.hpp"
#include "ftwire/planning/motion_validator.hpp"

namespace ftwire::planning {
namespace {

using test::from_hat;
using test::hat;
using test::scene_path;

class Validity_ : public ::testing::Test {
 protected:
  void SetUp() override {
    problem = test::load_scene("narrow_passage");
    model = make_rod_model(problem.wire, 50);
    planner = std::make_unique<WirePlanner>(model, problem.scene, problem.config);
  }
  Problem problem;
  std::shared_ptr<WireModel> model;
  std::unique_ptr<WirePlanner> planner;
};

TEST_F(Validity_, StartAndGoalOfTheScenarioAreValid) {
  EXPECT_TRUE(planner->check(problem.start).valid()) << planner->check(problem.start).message();
  EXPECT_TRUE(planner->check(problem.goal).valid()) << planner->check(problem.goal).message();
}

TEST_F(Validity_, PureMomentArcThroughThePostCollides) {
  // Pure moment τ3: planar arc of curvature κ = τ3/c3. κ = 1.5 1/m crosses x = 0.35 m at
  // y = (1 − cos(asin(κx)))/κ = 0.095 m, inside post_left (y ∈ [0.025, 0.125]).
  const double kappa = 1.5;
  const Vec6 a = (Vec6() << 0, 0, kappa * problem.wire.c(2), 0, 0, 0).finished();
  const auto v = planner->check(a);
  EXPECT_EQ(v.reason, Invalidity::kCollision) << v.message();
  EXPECT_NE(v.message().find("post_left"), std::string::npos) << v.message();
  // The mirrored arc hits the other post.
  const auto w = planner->check(-a);
  EXPECT_EQ(w.reason, Invalidity::kCollision);
  EXPECT_NE(w.message().find("post_right"), std::string::npos) << w.message();
}

TEST_F(Validity_, SingularWrenchIsRejected) {
  // Straight wire under pure axial tension: (a2, a3, a5, a6) = 0.
  const auto v = planner->check(from_hat(problem, hat(0, 0, 0, 2.0, 0, 0)));
  EXPECT_EQ(v.reason, Invalidity::kSingular) << v.message();
}

TEST_F(Validity_, EulerBucklingIsUnstable) {
  // Axial compression F = 1.3·(2π)²·c3/L² (Euler's clamped column: first conjugate point at
  // t* = 2π√(c3/F) = L/√1.3 < L), with a tiny bending moment to leave the singular set.
  const double F = 1.3 * 4.0 * M_PI * M_PI * problem.wire.c(2) / (problem.wire.L * problem.wire.L);
  const Vec6 a = (Vec6() << 0, 0, 1e-4, -F, 0, 0).finished();
  const auto v = planner->check(a);
  EXPECT_EQ(v.reason, Invalidity::kUnstable) << v.message();
}

TEST_F(Validity_, OverlappingLoopIsRejected) {
  // Pure moment with κL = 7 rad > 2π: the planar circle overlaps itself.
  const Vec6 a = (Vec6() << 0, 0, 7.0 / problem.wire.L * problem.wire.c(2), 0, 0, 0).finished();
  const auto v = planner->check(a);
  EXPECT_FALSE(v.valid());
  EXPECT_TRUE(v.reason == Invalidity::kSelfIntersecting || v.reason == Invalidity::kUnstable) << v.message();
  const auto s = model->evaluate(a);
  EXPECT_TRUE(s.self_intersecting);
}

TEST_F(Validity_, WorkspaceLimitsTheSecondGripper) {
  // Start arc: radius R = L/2.5, angle 2.5 rad: |b| = 2R sin(1.25) = 0.623 m.
  PlannerConfig cfg = problem.config;
  cfg.workspace.kind = Workspace::Kind::kSphere;
  cfg.workspace.radius = 0.6;
  WirePlanner small(model, problem.scene, cfg);
  EXPECT_EQ(small.check(problem.start).reason, Invalidity::kOutsideWorkspace);
  cfg.workspace.radius = 0.65;
  WirePlanner big(model, problem.scene, cfg);
  EXPECT_TRUE(big.check(problem.start).valid());
}

TEST_F(Validity_, OutOfBounds) {
  EXPECT_EQ(planner->check(from_hat(problem, hat(0, 0, 9, 0, 0, 0))).reason, Invalidity::kOutOfBounds);
}

TEST_F(Validity_, MotionValidatorRejectsTheStraightLineThroughThePost) {
  auto space = std::make_shared<WireStateSpace>(model, problem.config);
  auto si = std::make_shared<ompl::base::SpaceInformation>(space);
  auto checker = std::make_shared<WireValidityChecker>(si, space, problem.scene, problem.config);
  si->setStateValidityChecker(checker);
  si->setMotionValidator(std::make_shared<WireMotionValidator>(si));
  si->setup();
  ompl::base::ScopedState<> s1(si), s2(si);
  space->set_wrench(s1.get(), problem.start);
  space->set_wrench(s2.get(), problem.goal);
  // Resolution: ‖ŝ2 − ŝ1‖ = ‖(0, −1, −2.5, 0, 0, 0)‖ = 2.693 → ceil(2.693 / 0.05) = 54 segments.
  EXPECT_EQ(space->validSegmentCount(s1.get(), s2.get()), 54u);
  EXPECT_FALSE(si->checkMotion(s1.get(), s2.get()));
  std::pair<ompl::base::State*, double> last{si->allocState(), 0.0};
  EXPECT_FALSE(si->checkMotion(s1.get(), s2.get(), last));
  EXPECT_GT(last.second, 0.0);
  EXPECT_LT(last.second, 1.0);
  EXPECT_TRUE(checker->isValid(last.first));
  si->freeState(last.first);
  // Without obstacles the same motion is valid.
  auto checker2 = std::make_shared<WireValidityChecker>(si, space, collision::Scene{}, problem.config);
  si->setStateValidityChecker(checker2);
  EXPECT_TRUE(si->checkMotion(s1.get(), s2.get()));
  EXPECT_GE(checker2->checks(), 47);
}

TEST(Problem, MalformedProblemGivesOneLineError) {
  const auto path = std::filesystem::temp_directory_path() / "ftwire_bad_problem.yaml";
  {
    std::ofstream f(path);
    f << "obstacles: []\nproblem:\n  start_hat: [0, 0, 1]\n  goal_hat: [0, 0, 1, 0, 0, 0]\n";
  }
  try {
    load_problem(path.string());
    FAIL() << "accepted";
  } catch (const collision::SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("start_hat must be a list of 6 numbers"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace ftwire::planning
