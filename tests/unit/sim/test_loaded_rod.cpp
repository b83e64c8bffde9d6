/// Gravity-loaded rod: variational equations vs finite differences, balance laws, closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/loaded_rod.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::sim {
namespace {

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

Wire cable() { return preset("cable-3mm-500"); }

/// J(L) and M(L) against central differences, for a loaded, pre-curved wire with a tilted base.
void check_jacobian(const Wire& w, const Vec3& g, const Vec6& a_hat) {
  const Vec6 a = denormalise(w, a_hat);
  RodOptions o;
  o.steps = 400;
  const RodResult r = integrate_rod(w, g, a, o);
  ASSERT_TRUE(r.ok) << r.error;
  Mat6 Jfd, Mfd;
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * (j < 3 ? w.c(1) / w.L : w.c(1) / (w.L * w.L));
    Vec6 ap = a, am = a;
    ap(j) += h;
    am(j) -= h;
    const RodResult rp = integrate_rod(w, g, ap, o);
    const RodResult rm = integrate_rod(w, g, am, o);
    Jfd.col(j) =
        (geometry::log_se3(r.tip.inverse() * rp.tip) - geometry::log_se3(r.tip.inverse() * rm.tip)) / (2 * h);
    Mfd.col(j) = (rp.tip_wrench - rm.tip_wrench) / (2 * h);
  }
  // Compare in dimensionless units so that one tolerance fits every block.
  Mat6 S = Mat6::Identity();
  S.diagonal().tail<3>().setConstant(1.0 / w.L);
  Mat6 C = Mat6::Identity();
  C.diagonal().head<3>().setConstant(w.c(1) / w.L);
  C.diagonal().tail<3>().setConstant(w.c(1) / (w.L * w.L));
  const Mat6 Jn = S * r.jacobian * C, Jfdn = S * Jfd * C;
  const Mat6 Mn = C.inverse() * r.dmu_da * C, Mfdn = C.inverse() * Mfd * C;
  EXPECT_LT((Jn - Jfdn).norm(), 1e-6 * (1.0 + Jn.norm())) << "J\n" << Jn << "\nFD\n" << Jfdn;
  EXPECT_LT((Mn - Mfdn).norm(), 1e-6 * (1.0 + Mn.norm())) << "M\n" << Mn << "\nFD\n" << Mfdn;
}

TEST(LoadedRod, JacobianMatchesFiniteDifferencesWithGravity) {
  Wire w = preset("nitinol-2mm-820");
  w.u_rest = Vec3(0.3, -0.5, 1.0);
  const Vec3 g =
      Pose(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).linear().transpose() * Vec3(0, 0, -9.81);
  check_jacobian(w, g, vec6(0.3, -1.0, 2.0, 0.5, 1.5, -2.0));
  check_jacobian(cable(), g, vec6(-0.2, 4.0, -3.0, 10.0, -20.0, 5.0));
}

TEST(LoadedRod, GravityTermMatters) {
  // The loaded J differs from the gravity-free J of the same a (the −K J term is not dead code).
  const Wire w = cable();
  const Vec6 a = denormalise(w, vec6(0, 1, 2, 0, 3, 1));
  const RodResult r0 = integrate_rod(w, Vec3::Zero(), a);
  const RodResult r1 = integrate_rod(w, Vec3(0, 0, -9.81), a);
  EXPECT_GT((r0.jacobian - r1.jacobian).norm(), 1e-3 * r0.jacobian.norm());
}

TEST(LoadedRod, GravityFreeConservedQuantities) {
  // Without weight: world force, world moment, |f|², τ·f, H = Σ τ_i²/(2c_i) + f1 (straight rest shape).
  const Wire w = preset("nitinol-3mm-910");
  const Vec6 a = denormalise(w, vec6(0.4, -1.2, 2.5, 1.0, -3.0, 2.0));
  RodOptions o;
  o.steps = 400;
  const RodResult r = integrate_rod(w, Vec3::Zero(), a, o);
  ASSERT_TRUE(r.ok);
  const Mat3 R = r.tip.linear();
  const Vec3 p = r.tip.translation();
  const Vec3 tL = r.tip_wrench.head<3>(), fL = r.tip_wrench.tail<3>();
  const Vec3 t0 = a.head<3>(), f0 = a.tail<3>();
  EXPECT_LT((R * fL - f0).norm(), 1e-9 * f0.norm());
  EXPECT_LT((R * tL + p.cross(R * fL) - t0).norm(), 1e-9 * (t0.norm() + f0.norm() * w.L));
  EXPECT_NEAR(fL.squaredNorm(), f0.squaredNorm(), 1e-9 * f0.squaredNorm());
  EXPECT_NEAR(tL.dot(fL), t0.dot(f0), 1e-9 * t0.norm() * f0.norm());
  auto H = [&](const Vec3& t, const Vec3& f) {
    return 0.5 * t.cwiseProduct(w.c.cwiseInverse()).dot(t) + f(0);
  };
  EXPECT_NEAR(H(tL, fL), H(t0, f0), 1e-9 * std::abs(H(t0, f0)) + 1e-12);
}

TEST(LoadedRod, WorldForceAndMomentBalanceUnderGravity) {
  // The base reaction equals the tip wrench plus the wire's weight (force) and the moments
  // balance about the base point: R(L)μ_f(L) + w·L = a_f;  a_τ = R τ(L) + p × R f(L) + ∫ p × w dt.
  Wire w = cable();
  const Vec3 g(1.0, -2.0, -9.5);
  const Vec6 a = denormalise(w, vec6(0.5, 2.0, -1.0, 3.0, 4.0, -6.0));
  RodOptions o;
  o.steps = 400;
  o.points = 401;
  const RodResult r = integrate_rod(w, g, a, o);
  ASSERT_TRUE(r.ok);
  const Vec3 wl = w.rho_a * g;
  const Mat3 R = r.tip.linear();
  const Vec3 f_tip = R * r.tip_wrench.tail<3>();
  EXPECT_LT((a.tail<3>() - (f_tip + wl * w.L)).norm(), 1e-9 * a.tail<3>().norm());
  // ∫ p dt by Simpson on the 401 nodes (integration nodes, so exact to O(h⁴)).
  Vec3 int_p = Vec3::Zero();
  const double h = w.L / 400;
  for (int i = 0; i <= 400; ++i) int_p += (i == 0 || i == 400 ? 1.0 : (i % 2 ? 4.0 : 2.0)) * r.points[i];
  int_p *= h / 3.0;
  const Vec3 m = R * r.tip_wrench.head<3>() + r.tip.translation().cross(f_tip) + int_p.cross(wl);
  EXPECT_LT((a.head<3>() - m).norm(), 1e-8 * a.head<3>().norm());
}

TEST(LoadedRod, HorizontalCantileverMatchesBeamFormula) {
  // Clamped base, horizontal; free tip: find a with μ(L) = 0 by Newton on M(L). Small gravity
  // number → tip deflection w L⁴/(8 EI), base force w L (exact), base moment w L²/2.
  Wire w = preset("nitinol-2mm-630");
  w.L = 0.2;                  // γ = 0.0116
  const Vec3 g(0, 0, -9.81);  // base frame = world (x horizontal, z up)
  const double wl = w.rho_a * 9.81;
  Vec6 a = Vec6::Zero();
  RodOptions o;
  o.steps = 200;
  o.stability = false;
  for (int it = 0; it < 10; ++it) {
    const RodResult r = integrate_rod(w, g, a, o);
    a -= r.dmu_da.partialPivLu().solve(r.tip_wrench);
  }
  const RodResult r = integrate_rod(w, g, a, o);
  EXPECT_LT(r.tip_wrench.norm(), 1e-12);
  EXPECT_NEAR(a(5), -wl * w.L, 1e-12);  // the wire pulls the base down with its weight
  const double delta = wl * std::pow(w.L, 4) / (8 * w.c(1));
  const double gamma = gravity_number(w, 9.81);
  EXPECT_NEAR(-r.tip.translation()(2), delta, 0.01 * gamma * delta + 1e-9);
  EXPECT_NEAR(a(1), wl * w.L * w.L / 2, 0.01 * gamma * wl * w.L * w.L / 2);  // τ2: moment about y
  EXPECT_NEAR(r.tip.translation()(1), 0.0, 1e-14);
}

TEST(LoadedRod, EulerColumnConjugatePoint) {
  // Gravity-free, compression F along the tangent (wire pushes the base: f1 = −F), tiny lateral
  // imperfection: first conjugate point t* = 2π√(c3/F). c2 > c3 so that the two bending planes
  // do not buckle at the same t (a double root, invisible to a sign test).
  Wire w = preset("nitinol-2mm-820");
  w.rho_a = 0.0;
  w.c(1) = 0.08;
  const double F = 4.0;
  const double t_star = 2 * std::numbers::pi * std::sqrt(w.c(2) / F);  // 0.737 m < L
  RodOptions o;
  o.steps = 400;
  const RodResult r = integrate_rod(w, Vec3::Zero(), vec6(0, 0, 0, -F, 1e-4 * F, 0), o);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.stability.stable);
  EXPECT_NEAR(r.stability.conjugate_t, t_star, 1e-3 * t_star);
  // Below the Euler load the same column is stable.
  const RodResult r2 =
      integrate_rod(w, Vec3::Zero(), vec6(0, 0, 0, -0.5 * F * std::pow(t_star / w.L, 2), 1e-4 * F, 0), o);
  EXPECT_TRUE(r2.stability.stable);
}

TEST(LoadedRod, GreenhillTwistedRod) {
  // Clamped rod under pure twist M (isotropic bending c2 = c3): M·t*/c2 = 8.98682.
  Wire w = preset("nitinol-2mm-820");
  w.rho_a = 0.0;
  const double M = 8.98682 * w.c(1) / 0.6;  // t* = 0.6 m
  RodOptions o;
  o.steps = 800;
  const RodResult r = integrate_rod(w, Vec3::Zero(), vec6(M, 1e-9, 0, 0, 0, 1e-9), o);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.stability.stable);
  EXPECT_NEAR(r.stability.conjugate_t, 0.6, 2e-3);
}

TEST(LoadedRod, GravityInBaseFrameFollowsBaseOrientation) {
  const Pose base(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()));  // wire x points down
  const Vec3 g = gravity_in_base(base, Vec3(0, 0, -9.81));
  EXPECT_NEAR(g(0), 9.81, 1e-12);
  // Hanging wire: free tip means a = weight along +x (the wire pulls the base down).
  const Wire w = cable();
  Wire straight = w;
  straight.u_rest.setZero();
  const Vec6 a = vec6(0, 0, 0, w.rho_a * 9.81 * w.L, 0, 0);
  const RodResult r = integrate_rod(straight, g, a, RodOptions{.stability = false});
  EXPECT_LT(r.tip_wrench.norm(), 1e-12);
  EXPECT_NEAR(r.tip.translation()(0), w.L, 1e-12);
}

TEST(LoadedRod, RejectsBadInput) {
  Wire w = cable();
  w.L = -1;
  EXPECT_FALSE(integrate_rod(w, Vec3::Zero(), Vec6::Zero()).ok);
  EXPECT_FALSE(integrate_rod(cable(), Vec3::Zero(), Vec6::Constant(NAN)).ok);
}

}  // namespace
}  // namespace ftwire::sim
