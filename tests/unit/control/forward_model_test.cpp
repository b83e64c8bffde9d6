/// The controller's forward model (forward_model.hpp): the weightless limit is rod::forward
/// exactly, the loaded model is the simulator's rod, its Jacobian is the derivative of its tip
/// (central differences), its equilibrium solver inverts it, and a controller step on a heavy
/// wire contracts the error as the law says only with the loaded model.
#include "ftwire/control/forward_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/control/control_law.hpp"
#include "ftwire/control/open_loop.hpp"
#include "ftwire/control/safety.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sim/presets.hpp"
#include "heavy_wire.hpp"

namespace ftwire::control {
namespace {

using Heavy = test::HeavyWire;

double pose_gap(const Pose& x, const Pose& y) { return geometry::log_se3(x.inverse() * y).norm(); }

TEST(ForwardModel, InactiveLoadingIsTheWeightlessRodExactlyAndActiveIsTheSimulatorsRod) {
  const Heavy h;
  const Vec6 a = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.stability = false;
  fo.self_intersection = false;
  const rod::ForwardResult fr = rod::forward(h.p, a, fo);
  ASSERT_TRUE(fr.ok);
  for (const Loading& inactive :
       {Loading{}, Loading{h.load.line_density_kg_m, Vec3::Zero()}, Loading{0.0, h.load.gravity_base}}) {
    ASSERT_FALSE(inactive.active());
    const ModelPoint m = evaluate_model(h.p, inactive, a, true, false);
    ASSERT_TRUE(m.ok) << m.error;
    EXPECT_EQ(m.tip.matrix(), fr.tip.matrix());
    EXPECT_EQ(m.jacobian, fr.jacobian);
  }
  const ModelPoint loaded = evaluate_model(h.p, h.load, a, true, false);
  ASSERT_TRUE(loaded.ok) << loaded.error;
  EXPECT_FALSE(loaded.singular);
  rod::ForwardOptions o;
  o.points = 2;
  o.steps = 400;
  o.stability = false;
  o.integrator = rod::Integrator::kCvode;  // the adaptive reference of the same loaded equations
  o.rtol = 1e-11;
  o.load = rod::weight(h.load.line_density_kg_m, h.load.gravity_base);
  const rod::ForwardResult fine = rod::forward(h.p, a, o);
  ASSERT_TRUE(fine.ok);
  EXPECT_LT(pose_gap(loaded.tip, fine.tip), 1e-6) << "the loaded model is the rod under its weight";
  const double sag = (loaded.tip.translation() - fr.tip.translation()).norm();
  EXPECT_GT(sag, 0.01) << "the weight moves the tip of this wire by centimetres";
  std::printf("[ measured ] tip moved by the weight: %.1f mm\n", sag * 1e3);
}

TEST(ForwardModel, LoadedJacobianIsTheDerivativeOfTheTip) {
  const Heavy h;
  const Vec6 a = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  const ModelPoint m = evaluate_model(h.p, h.load, a, true, false);
  ASSERT_TRUE(m.ok) << m.error;
  const Vec6 scale = rod::denormalise(h.p, Vec6::Ones());
  for (int j = 0; j < 6; ++j) {
    const double d = 1e-5 * scale(j);
    Vec6 ap = a;
    Vec6 am = a;
    ap(j) += d;
    am(j) -= d;
    const ModelPoint mp = evaluate_model(h.p, h.load, ap, false, false);
    const ModelPoint mm = evaluate_model(h.p, h.load, am, false, false);
    ASSERT_TRUE(mp.ok && mm.ok);
    const Vec6 fd =
        (geometry::log_se3(m.tip.inverse() * mp.tip) - geometry::log_se3(m.tip.inverse() * mm.tip)) /
        (2.0 * d);
    EXPECT_LT((fd - m.jacobian.col(j)).norm(), 1e-5 * m.jacobian.col(j).norm() + 1e-9) << "column " << j;
  }
}

TEST(ForwardModel, EquilibriumAtAModelPoseReturnsItsWrench) {
  const Heavy h;
  const Vec6 a = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  const Vec6 seed = a + rod::denormalise(h.p, (Vec6() << 0.05, -0.05, 0.05, 0.1, -0.1, 0.1).finished());
  for (const Loading& load : {Loading{}, h.load}) {
    const ModelPoint m = evaluate_model(h.p, load, a, false, false);
    ASSERT_TRUE(m.ok);
    std::string why;
    const auto eq = model_equilibrium(h.p, load, m.tip, seed, &why);
    ASSERT_TRUE(eq) << why;
    EXPECT_LT(rod::distance(h.p, *eq, a), 1e-6) << (load.active() ? "loaded" : "weightless");
  }
}

/// One step of δb = K·J(ã)(a_g − ã) on the heavy wire (the plant is the loaded rod): the state
/// reached is the linear prediction ã + K(a_g − ã) up to second order, so its deviation as a
/// fraction of the step shrinks with K (∝ K). With the weightless model's J the first-order term
/// itself is wrong: the deviation stays of the order of the step whatever K.
TEST(ForwardModel, AStepOnAHeavyWireFollowsTheLawOnlyWithTheLoadedJacobian) {
  const Heavy h;
  const Vec6 a = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  const Vec6 g = h.a(0.1, 1.3, -0.1, 1.0, 3.4, -0.6);
  const StepLimits loose{10.0, 10.0};
  const ModelPoint here = evaluate_model(h.p, h.load, a, false, false);
  ASSERT_TRUE(here.ok);
  const auto deviation = [&](double K, const Loading& model) {
    const Step s = compute_step(h.p, a, g, K, loose, model);
    EXPECT_TRUE(s.ok) << s.error;
    // The arm moves from where it is (the true tip) by the step's twist.
    const Pose b1 = next_pose(here.tip, s.twist);
    std::string why;
    const auto a1 = model_equilibrium(h.p, h.load, b1, s.predicted_a, &why);
    EXPECT_TRUE(a1) << why;
    return a1 ? rod::distance(h.p, *a1, s.predicted_a) / (K * rod::distance(h.p, g, a)) : NAN;
  };
  const double loaded_big = deviation(0.01, h.load);
  const double loaded_small = deviation(0.002, h.load);
  const double weightless_big = deviation(0.01, Loading{});
  const double weightless_small = deviation(0.002, Loading{});
  std::printf(
      "[ measured ] step off its prediction (fraction of the step) at K = 0.01 / 0.002: loaded %.4f / "
      "%.4f, weightless %.4f / %.4f\n",
      loaded_big, loaded_small, weightless_big, weightless_small);
  EXPECT_LT(loaded_big, 0.1);
  EXPECT_NEAR(loaded_big / loaded_small, 5.0, 1.0) << "second order: ∝ K";
  EXPECT_GT(weightless_small, 0.5) << "first order: the weightless Jacobian is wrong on this wire";
  EXPECT_GT(weightless_small, 20.0 * loaded_small);
}

TEST(ForwardModel, TheOpenLoopAndTheStabilityCheckUseTheLoadedModel) {
  const Heavy h;
  const Vec6 a0 = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  const Vec6 a1 = h.a(0.1, 1.3, -0.1, 1.0, 3.4, -0.6);
  const ModelPoint m0 = evaluate_model(h.p, h.load, a0, false, false);
  const ModelPoint m1 = evaluate_model(h.p, h.load, a1, false, false);
  ASSERT_TRUE(m0.ok && m1.ok);
  const OpenLoopPlan plan = plan_open_loop(h.p, m0.tip, a0, {a1}, true, h.load);
  ASSERT_TRUE(plan.ok) << plan.error;
  EXPECT_LT(pose_gap(plan.poses.front(), m1.tip), 1e-9) << "b_k = b0·Γ(a0)⁻¹·Γ(a_k) with the loaded Γ";
  Step s;
  s.predicted_a = a1;
  s.model_pose = m0.tip;
  EXPECT_TRUE(check_predicted_stability(h.p, s, Prediction::kLinear, h.load).ok());
}

TEST(ForwardModel, BadLoadingOrStateIsAnErrorNotASilentModel) {
  const Heavy h;
  const Vec6 a = h.a(0.3, 1.0, -0.4, 1.5, 3.0, -1.0);
  const ModelPoint neg = evaluate_model(h.p, Loading{-1.0, h.load.gravity_base}, a, true, false);
  EXPECT_FALSE(neg.ok);
  EXPECT_NE(neg.error.find("line density"), std::string::npos) << neg.error;
  EXPECT_FALSE(evaluate_model(h.p, Loading{0.05, Vec3(0.0, NAN, 0.0)}, a, true, false).ok);
  EXPECT_FALSE(evaluate_model(h.p, h.load, Vec6::Constant(NAN), true, false).ok);
  rod::WireParams bad = h.p;
  bad.L = -1.0;
  EXPECT_FALSE(evaluate_model(bad, h.load, a, true, false).ok);
  EXPECT_FALSE(compute_step(h.p, a, a, 0.2, {}, Loading{NAN, Vec3::Zero()}).ok);
  ControllerConfig c;
  c.loading.line_density_kg_m = -0.1;
  ASSERT_TRUE(c.validate());
  EXPECT_NE(c.validate()->find("line density"), std::string::npos);
  std::string why;
  EXPECT_FALSE(model_equilibrium(h.p, Loading{-1.0, Vec3::Zero()}, Pose::Identity(), a, &why));
  EXPECT_FALSE(why.empty());
}

}  // namespace
}  // namespace ftwire::control
