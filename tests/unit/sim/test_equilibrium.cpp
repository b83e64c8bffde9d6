/// Boundary value problem q(L) = b under gravity: recovery, balance laws, gravity-free limit.
#include <gtest/gtest.h>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "ftwire/sim/presets.hpp"

#if FTWIRE_SIM_TEST_HAVE_ROD
#include "ftwire/rod/forward.hpp"
#endif

namespace ftwire::sim {
namespace {

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

/// The one rod model for the simulated wire under g (base frame).
rod::ForwardResult model(const Wire& w, const Vec3& g, const Vec6& a, int steps = 0) {
  return rod::forward(w.params(), a, w.model_options(g, steps));
}

TEST(Equilibrium, NewtonRecoversTheWrenchOfAKnownShape) {
  // b = q(L; a*) from a known a*, Newton from a perturbed seed must return a* (unique nearby).
  for (const char* name : {"nitinol-2mm-820", "nitinol-3mm-910", "cable-3mm-920"}) {
    const Wire w = preset(name);
    const Vec3 g = Vec3(0.3, -0.2, -9.7);
    const Vec6 a_star = denormalise(w, vec6(0.4, 2.0, -3.0, 2.0, 4.0, -3.0));
    const rod::ForwardResult r = model(w, g, a_star);
    ASSERT_TRUE(r.ok);
    const Vec6 seed = denormalise(w, normalise(w, a_star) + vec6(0.2, -0.2, 0.3, 0.5, -0.4, 0.3));
    const Equilibrium e = solve_equilibrium(w, g, r.tip, seed);
    ASSERT_TRUE(e.converged) << name << ": " << e.error;
    EXPECT_LT(e.residual, 1e-10);
    EXPECT_LT(distance(w, e.a, a_star), 1e-7) << name;
    EXPECT_LT(e.iterations, 15);
  }
}

TEST(Equilibrium, BaseReactionBalancesWeightPlusTipWrench) {
  // World force balance at a solved equilibrium: R_wb·a_f = R_wb·R(L)·μ_f(L) + ρA·L·g_world.
  const Wire w = preset("cable-3mm-500");
  Pose base = Pose::Identity();
  base.linear() = Eigen::AngleAxisd(0.4, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  const Vec3 g_world(0, 0, -kStandardGravity);
  const Vec3 g = rod::gravity_in_base(base, g_world);
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.3, 0.1, -0.05);
  b.linear() = Eigen::AngleAxisd(-0.8, Vec3::UnitZ()).toRotationMatrix();
  const Equilibrium e0 = solve_cold(w, g, b);
  ASSERT_TRUE(e0.converged) << e0.error;
  // Re-solve on a fine grid so that truncation (not the balance law) is below 1e-10.
  const Equilibrium e = solve_equilibrium(w, g, b, e0.a, SolveOptions{.steps = 400});
  ASSERT_TRUE(e.converged) << e.error;
  const rod::ForwardResult r = model(w, g, e.a, 400);
  EXPECT_LT(pose_residual(w, b, r.tip), 1e-10);
  const Mat3 Rw = base.linear();
  const Vec3 reaction = Rw * e.a.tail<3>();
  const Vec3 carried = Rw * r.tip.linear() * r.tip_wrench.tail<3>() + w.rho_a * w.L * g_world;
  EXPECT_LT((reaction - carried).norm(), 1e-10 * (1.0 + reaction.norm()));
  // Gravity visibly loads the base: the weight share is a sizeable part of the vertical force.
  EXPECT_GT(w.rho_a * w.L * kStandardGravity, 0.05);
}

TEST(Equilibrium, ColdStartFindsAStableSolution) {
  const Wire w = preset("nitinol-2mm-820");
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.6 * w.L, 0.1 * w.L, 0.0);
  b.linear() = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
  const Equilibrium e = solve_cold(w, Vec3(0, 0, -kStandardGravity), b);
  ASSERT_TRUE(e.converged) << e.error;
  EXPECT_TRUE(e.stable);
  EXPECT_LT(e.residual, 1e-10);
  // Gravity-free solution at the same b differs by the weight (tenths of a newton at most).
  const Equilibrium f = solve_gravity_free(w, b);
  ASSERT_TRUE(f.converged);
  const double df = (e.a.tail<3>() - f.a.tail<3>()).norm();
  EXPECT_GT(df, 0.01);
  EXPECT_LT(df, 1.0);
}

TEST(Equilibrium, ZeroGravityEqualsGravityFreeModel) {
  // With rho_a = 0 or g = 0 the simulator's wire is the weightless rod: bit for bit the same tip
  // and J as rod::forward without load (one model).
  Wire w = preset("nitinol-2mm-820");
  const Vec6 a = denormalise(w, vec6(0.3, 1.5, -2.0, 1.0, -3.0, 2.5));
  Wire massless = w;
  massless.rho_a = 0.0;
  const rod::ForwardResult r0 = model(w, Vec3::Zero(), a);
  const rod::ForwardResult r1 = model(massless, Vec3(0, 0, -9.81), a);
  rod::ForwardOptions plain;
  plain.points = 2;
  plain.self_intersection = false;
  const rod::ForwardResult r2 = rod::forward(w.params(), a, plain);
  EXPECT_EQ(r0.tip.matrix(), r2.tip.matrix());
  EXPECT_EQ(r1.jacobian, r2.jacobian);
  EXPECT_EQ(r0.stable, r2.stable);
}

}  // namespace
}  // namespace ftwire::sim
