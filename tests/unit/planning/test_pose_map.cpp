// with_pose_map: the gripper pose comes from the map, everything else from the base model; the
// validity checker's workspace and gripper-shape tests then judge the map's pose; a map that
// refuses makes the state invalid with its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common.hpp"
#include "ftwire/planning/pose_map.hpp"

namespace ftwire::planning {
namespace {

using test::from_hat;
using test::hat;

class PoseMap_ : public ::testing::Test {
 protected:
  void SetUp() override {
    problem = test::load_scene("open");
    base = make_rod_model(problem.wire, 50);
  }
  Problem problem;
  std::shared_ptr<WireModel> base;
};

/// Γ(a) translated by d (m, base wire frame): a map that is the model's pose but for the offset.
PoseMap shifted_by(std::shared_ptr<WireModel> model, const Vec3& d) {
  return [model, d](const Vec6& a, Pose& b, std::string& why) {
    const ModelSample s = model->evaluate(a);
    if (!s.ok) {
      why = s.error;
      return false;
    }
    b = s.tip;
    b.translation() += d;
    return true;
  };
}

TEST_F(PoseMap_, TipIsTheMapsAndTheRestTheBaseModels) {
  const Vec3 d(0.3, -0.2, 0.1);
  const auto mapped = with_pose_map(base, shifted_by(base, d), "shifted");
  const Vec6 a = problem.start;
  const ModelSample s0 = base->evaluate(a);
  const ModelSample s1 = mapped->evaluate(a);
  ASSERT_TRUE(s0.ok && s1.ok) << s0.error << s1.error;
  EXPECT_LT((s1.tip.translation() - s0.tip.translation() - d).norm(), 1e-15);
  EXPECT_LT((s1.tip.linear() - s0.tip.linear()).norm(), 1e-15);
  ASSERT_EQ(s1.points.size(), s0.points.size());
  for (std::size_t k = 0; k < s0.points.size(); ++k) EXPECT_EQ(s1.points[k], s0.points[k]) << k;
  EXPECT_EQ(s1.stable, s0.stable);
  EXPECT_EQ(s1.self_intersecting, s0.self_intersecting);
  const Vec6 x = hat(0.1, -0.2, 0.3, 1.0, 2.0, -3.0);
  EXPECT_EQ(mapped->normalise(x), base->normalise(x));
  EXPECT_EQ(mapped->denormalise(x), base->denormalise(x));
  EXPECT_EQ(&mapped->params(), &base->params());
}

TEST_F(PoseMap_, WorkspaceIsJudgedOnTheMapsPose) {
  // |Γ(a)| ≤ L: a sphere of radius 1.2 L holds every pose of the model, and none shifted by 3 L.
  Problem p = problem;
  p.config.workspace.kind = Workspace::Kind::kSphere;
  p.config.workspace.radius = 1.2 * p.wire.L;
  WirePlanner plain(base, p.scene, p.config);
  EXPECT_TRUE(plain.check(p.start).valid()) << plain.check(p.start).message();
  WirePlanner shifted(with_pose_map(base, shifted_by(base, Vec3(3.0 * p.wire.L, 0, 0)), "shifted"), p.scene,
                      p.config);
  const Validity v = shifted.check(p.start);
  EXPECT_EQ(v.reason, Invalidity::kOutsideWorkspace) << v.message();
}

TEST_F(PoseMap_, RefusingMapMakesTheStateInvalidWithItsReason) {
  const auto refusing = with_pose_map(
      base,
      [](const Vec6&, Pose&, std::string& why) {
        why = "out of its training range";
        return false;
      },
      "lambda m.pt");
  const ModelSample s = refusing->evaluate(problem.start);
  EXPECT_FALSE(s.ok);
  EXPECT_EQ(s.error, "lambda m.pt: out of its training range");
  WirePlanner planner(refusing, problem.scene, problem.config);
  const Validity v = planner.check(problem.start);
  EXPECT_EQ(v.reason, Invalidity::kModelFailed);
  EXPECT_NE(v.message().find("lambda m.pt: out of its training range"), std::string::npos) << v.message();
  // A non-finite pose is refused too; the singular set stays the base model's verdict.
  const auto nan_pose = with_pose_map(
      base,
      [](const Vec6&, Pose& b, std::string&) {
        b.translation().x() = std::nan("");
        return true;
      },
      "nan");
  EXPECT_FALSE(nan_pose->evaluate(problem.start).ok);
  const ModelSample sing = nan_pose->evaluate(from_hat(problem, hat(0, 0, 0, 2.0, 0, 0)));
  EXPECT_TRUE(sing.ok && sing.singular);
  EXPECT_THROW((void)with_pose_map(nullptr, shifted_by(base, Vec3::Zero()), "x"), std::invalid_argument);
  EXPECT_THROW((void)with_pose_map(base, PoseMap{}, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace ftwire::planning
