/// Control law and step limits: δb = K·J(ã)(a_g − ã) with the whole twist scaled to the limits.
#include <gtest/gtest.h>

#include "ftwire/control/control_law.hpp"
#include "ftwire/control/step_limits.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {
namespace {

const rod::WireParams kWire{};  // Nitinol 2 mm, L = 0.82 m

Vec6 hat_to_a(double t1, double t2, double t3, double f1, double f2, double f3) {
  return rod::denormalise(kWire, (Vec6() << t1, t2, t3, f1, f2, f3).finished());
}

TEST(StepLimits, ScaleKeepsDirectionAndMeetsTheBindingLimitExactly) {
  const StepLimits lim{0.01, 0.05};
  const Vec6 small = (Vec6() << 0.01, 0.0, 0.0, 0.0, 0.002, 0.0).finished();
  EXPECT_EQ(limit_scale(small, lim), 1.0);
  EXPECT_EQ(limit_twist(small, lim), small);
  const Vec6 big_v = (Vec6() << 0.01, 0.0, 0.0, 0.03, 0.04, 0.0).finished();  // ‖v‖ = 0.05
  const Vec6 lv = limit_twist(big_v, lim);
  EXPECT_NEAR(lv.tail<3>().norm(), 0.01, 1e-15);
  EXPECT_LE(lv.head<3>().norm(), 0.05);
  EXPECT_NEAR((lv.normalized() - big_v.normalized()).norm(), 0.0, 1e-15);
  const Vec6 big_w = (Vec6() << 0.0, 0.3, 0.4, 0.0, 0.0, 0.001).finished();  // ‖ω‖ = 0.5
  const Vec6 lw = limit_twist(big_w, lim);
  EXPECT_NEAR(lw.head<3>().norm(), 0.05, 1e-15);
  EXPECT_NEAR((lw.normalized() - big_w.normalized()).norm(), 0.0, 1e-15);
  const Vec6 both = (Vec6() << 1.0, 0.0, 0.0, 0.0, 0.0, 1.0).finished();  // rotation binds harder
  const Vec6 lb = limit_twist(both, lim);
  EXPECT_NEAR(lb.tail<3>().norm(), 0.01, 1e-15);
  EXPECT_LT(lb.head<3>().norm(), 0.05 + 1e-15);
  EXPECT_EQ(limit_scale(Vec6::Zero(), lim), 1.0);
  EXPECT_EQ(limit_scale(small, StepLimits{0.0, 0.1}), 0.0);
  EXPECT_EQ(limit_scale(Vec6::Constant(NAN), lim), 0.0);
}

TEST(StepLimits, ReachScaleMatchesTheClosedFormAndNeverLetsTheGripperGoFartherOut) {
  // Pure translation along the body x axis of a pose at (0.5, 0, 0): 0.5 + 0.2·s ≤ 0.6 → s = 0.5.
  const Pose b = geometry::Pose(Eigen::Translation3d(0.5, 0.0, 0.0));
  const Vec6 out = (Vec6() << 0, 0, 0, 0.2, 0, 0).finished();
  EXPECT_NEAR(reach_scale(b, out, 0.6), 0.5, 1e-8);
  EXPECT_EQ(reach_scale(b, out, 0.8), 1.0);
  // Rotated 90° about z: body x is base y, so ‖(0.5, 0.2·s, 0)‖ ≤ 0.52 → s = √(0.52² − 0.25)/0.2.
  Pose br = b;
  br.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  EXPECT_NEAR(reach_scale(br, out, 0.52), std::sqrt(0.52 * 0.52 - 0.25) / 0.2, 1e-8);
  // A twist with rotation: the shortened target sits on the bound, a little more leaves it.
  const Vec6 screw = (Vec6() << 0.3, -0.2, 0.5, 0.15, 0.05, -0.04).finished();
  const double s = reach_scale(b, screw, 0.55);
  ASSERT_GT(s, 0.0);
  ASSERT_LT(s, 1.0);
  EXPECT_LE(next_pose(b, s * screw).translation().norm(), 0.55);
  EXPECT_GT(next_pose(b, (s + 1e-6) * screw).translation().norm(), 0.55);
  // Already beyond the reach (0.5 > 0.4): inwards is free, outwards not at all.
  EXPECT_EQ(reach_scale(b, -out, 0.4), 1.0);
  EXPECT_LT(reach_scale(b, out, 0.4), 1e-8);
  EXPECT_EQ(reach_scale(b, Vec6::Constant(NAN), 0.6), 0.0);
  EXPECT_EQ(reach_scale(b, out, 0.0), 0.0);
  EXPECT_EQ(reach_scale(b, out, NAN), 0.0);
}

TEST(ControlLaw, StepIsGainTimesJacobianTimesErrorAndPredictsTheLinearState) {
  const Vec6 a = hat_to_a(0.5, 1.0, -0.5, 2.0, 3.0, -1.0);
  const Vec6 g = hat_to_a(0.3, 1.2, -0.2, 1.0, 3.5, -0.5);
  const StepLimits loose{10.0, 10.0};
  const Step s = compute_step(kWire, a, g, 0.2, loose);
  ASSERT_TRUE(s.ok) << s.error;
  rod::ForwardOptions fo;  // the controller's discretisation (the step count depends on points)
  fo.points = 2;
  fo.stability = false;
  fo.self_intersection = false;
  const auto fr = rod::forward(kWire, a, fo);
  ASSERT_TRUE(fr.ok);
  EXPECT_NEAR((s.jacobian - fr.jacobian).norm(), 0.0, 1e-12 * fr.jacobian.norm());
  EXPECT_NEAR((s.raw_twist - 0.2 * fr.jacobian * (g - a)).norm(), 0.0, 1e-12);
  EXPECT_EQ(s.scale, 1.0);
  EXPECT_NEAR((s.predicted_a - (a + 0.2 * (g - a))).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s.model_pose.matrix() - fr.tip.matrix()).norm(), 0.0, 1e-12);
  // The linear prediction agrees with the model's equilibrium at the target to second order.
  const Pose b1 = next_pose(fr.tip, s.twist);
  EXPECT_NEAR(geometry::log_se3(fr.tip.inverse() * b1).norm(), s.twist.norm(), 1e-12);

  const StepLimits tight{0.002, 0.01};
  const Step t = compute_step(kWire, a, g, 0.2, tight);
  ASSERT_TRUE(t.ok);
  EXPECT_LT(t.scale, 1.0);
  EXPECT_NEAR((t.twist - t.scale * t.raw_twist).norm(), 0.0, 1e-15);
  EXPECT_NEAR(std::max(t.twist.head<3>().norm() / 0.01, t.twist.tail<3>().norm() / 0.002), 1.0, 1e-12);
  EXPECT_NEAR((t.predicted_a - (a + t.scale * 0.2 * (g - a))).norm(), 0.0, 1e-15);
}

TEST(ControlLaw, BadInputsGiveAnErrorNotASilentStep) {
  const Vec6 a = hat_to_a(0.5, 1.0, -0.5, 2.0, 3.0, -1.0);
  EXPECT_FALSE(compute_step(kWire, a, Vec6::Constant(NAN), 0.2, {}).ok);
  EXPECT_FALSE(compute_step(kWire, Vec6::Constant(NAN), a, 0.2, {}).ok);
  const Step k0 = compute_step(kWire, a, a, 0.0, {});
  EXPECT_FALSE(k0.ok);
  EXPECT_NE(k0.error.find("gain"), std::string::npos);
  rod::WireParams bad = kWire;
  bad.L = -1.0;
  EXPECT_FALSE(compute_step(bad, a, a, 0.2, {}).ok);
}

}  // namespace
}  // namespace ftwire::control
