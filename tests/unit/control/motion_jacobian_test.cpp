/// MotionJacobian (motion_jacobian.hpp): J at the model's equilibrium for the arm's pose, not at
/// the (biased) measured wrench; J⁻¹·δb predicts the wrench change of a gripper motion to second
/// order; another branch, a bad pose and bad parameters are refused.
#include "ftwire/control/motion_jacobian.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sim/presets.hpp"
#include "heavy_wire.hpp"

namespace ftwire::control {
namespace {

using Heavy = test::HeavyWire;

const Vec6 kAHat = (Vec6() << 0.3, 1.0, -0.4, 1.5, 3.0, -1.0).finished();  // normalised

TEST(MotionJacobian, IsTheJacobianAtTheEquilibriumOfThePoseNotAtTheBiasedWrench) {
  const Heavy h;
  for (const Loading& load : {Loading{}, h.load}) {
    const Vec6 a = h.a(kAHat);
    const ModelPoint truth = evaluate_model(h.p, load, a, true, false);
    ASSERT_TRUE(truth.ok) << truth.error;
    // The sensor's bias: 0.3 normalised units on every axis.
    const Vec6 biased = h.a(kAHat + Vec6::Constant(0.3));
    const ModelPoint at_biased = evaluate_model(h.p, load, biased, true, false);
    ASSERT_TRUE(at_biased.ok);
    MotionJacobian mj(h.p, load);
    std::string error;
    const auto J = mj.at(truth.tip, biased, &error);
    ASSERT_TRUE(J) << error;
    ASSERT_TRUE(mj.equilibrium());
    EXPECT_LT(rod::distance(h.p, *mj.equilibrium(), a), 1e-6);
    EXPECT_LT((*J - truth.jacobian).norm(), 1e-5 * truth.jacobian.norm());
    // The biased J is measurably different (else this test could not tell the two apart).
    EXPECT_GT((at_biased.jacobian - truth.jacobian).norm(), 1e-2 * truth.jacobian.norm());
  }
}

TEST(MotionJacobian, PredictsTheWrenchChangeOfAMotionToSecondOrder) {
  const Heavy h;
  const Vec6 a0 = h.a(kAHat);
  const ModelPoint p0 = evaluate_model(h.p, h.load, a0, false, false);
  ASSERT_TRUE(p0.ok);
  const Vec6 dir = (Vec6() << 0.3, -0.2, 0.1, 0.02, -0.03, 0.01).finished();  // rad, m
  double prev_err = 0.0;
  for (double s : {0.1, 0.05, 0.025}) {
    MotionJacobian mj(h.p, h.load);
    const auto J = mj.at(p0.tip, a0);
    ASSERT_TRUE(J);
    const Pose b1 = p0.tip * geometry::exp_se3(dir * s);
    std::string error;
    const auto a1 = model_equilibrium(h.p, h.load, b1, a0, &error);
    ASSERT_TRUE(a1) << error;
    const Vec6 predicted = J->lu().solve(dir * s);
    const double err = rod::distance(h.p, a0 + predicted, *a1);
    const double change = rod::distance(h.p, a0, *a1);
    EXPECT_LT(err, 0.1 * change) << "step " << s;
    if (prev_err > 0.0) {
      EXPECT_LT(err, 0.35 * prev_err) << "the error must shrink ∝ step² (step " << s << ")";
    }
    prev_err = err;
    // Warm start: the next pose's equilibrium is found from the previous one.
    const auto J1 = mj.at(b1, Vec6::Constant(std::nan("")));
    EXPECT_FALSE(J1) << "a non-finite measured wrench is refused";
    ASSERT_TRUE(mj.at(b1, a0));
    EXPECT_LT(rod::distance(h.p, *mj.equilibrium(), *a1), 1e-6);
  }
}

TEST(MotionJacobian, RefusesAnotherBranchABadPoseAndBadParameters) {
  const Heavy h;
  const Vec6 a = h.a(kAHat);
  const ModelPoint p0 = evaluate_model(h.p, h.load, a, false, false);
  MotionJacobian mj(h.p, h.load);
  mj.max_seed_distance = 0.5;
  std::string error;
  EXPECT_FALSE(mj.at(p0.tip, h.a(kAHat + Vec6::Constant(0.4)), &error)) << "0.98 units from a fresh seed";
  EXPECT_NE(error.find("far from the measured wrench"), std::string::npos) << error;
  EXPECT_FALSE(mj.equilibrium());
  Pose bad = p0.tip;
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(mj.at(bad, a, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos) << error;
  EXPECT_TRUE(mj.at(p0.tip, a, &error)) << error;
  rod::WireParams bad_p = h.p;
  bad_p.L = -1.0;
  EXPECT_THROW(MotionJacobian(bad_p, h.load), std::invalid_argument);
  EXPECT_THROW(MotionJacobian(h.p, Loading{-1.0, h.load.gravity_base}), std::invalid_argument);
}

}  // namespace
}  // namespace ftwire::control
