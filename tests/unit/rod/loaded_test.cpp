/// The rod under a distributed load (its weight): variational equations against finite
/// differences, balance laws, closed forms, the CVODE reference, sixth-order convergence, and
/// the weightless limit of the one model (forward.hpp, ode.hpp).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::rod {
namespace {

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

/// The simulator's presets, written out (the rod tests do not depend on common/sim).
struct Heavy {
  WireParams p;
  double rho_a = 0.0;  ///< kg/m
};
Heavy nitinol_2mm(double L = 0.82) { return {{Vec3(0.042, 0.055, 0.055), L, Vec3::Zero(), 0.001}, 0.02026}; }
Heavy nitinol_3mm_910() { return {{Vec3(0.214, 0.278, 0.278), 0.91, Vec3::Zero(), 0.0015}, 0.04559}; }
Heavy cable() { return {{Vec3(9.0e-4, 1.2e-3, 1.2e-3), 0.5, Vec3(0, 0, 2.5), 0.0015}, 0.0180}; }

ForwardOptions loaded(const Heavy& w, const Vec3& g, int steps = 0) {
  ForwardOptions o;
  o.points = 2;
  o.self_intersection = false;
  o.load = weight(w.rho_a, g);
  o.steps = steps;
  return o;
}

/// J(L) and M(L) against central differences, for a loaded, pre-curved wire with a tilted base.
void check_jacobian(const Heavy& w, const Vec3& g, const Vec6& a_hat) {
  const WireParams& p = w.p;
  const Vec6 a = denormalise(p, a_hat);
  const ForwardOptions o = loaded(w, g, 400);
  const ForwardResult r = forward(p, a, o);
  ASSERT_TRUE(r.ok) << r.error;
  Mat6 Jfd, Mfd;
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-6 * (j < 3 ? p.c(1) / p.L : p.c(1) / (p.L * p.L));
    Vec6 ap = a, am = a;
    ap(j) += h;
    am(j) -= h;
    const ForwardResult rp = forward(p, ap, o);
    const ForwardResult rm = forward(p, am, o);
    Jfd.col(j) =
        (geometry::log_se3(r.tip.inverse() * rp.tip) - geometry::log_se3(r.tip.inverse() * rm.tip)) / (2 * h);
    Mfd.col(j) = (rp.tip_wrench - rm.tip_wrench) / (2 * h);
  }
  // Compare in dimensionless units so that one tolerance fits every block.
  Mat6 S = Mat6::Identity();
  S.diagonal().tail<3>().setConstant(1.0 / p.L);
  Mat6 C = Mat6::Identity();
  C.diagonal().head<3>().setConstant(p.c(1) / p.L);
  C.diagonal().tail<3>().setConstant(p.c(1) / (p.L * p.L));
  const Mat6 Jn = S * r.jacobian * C, Jfdn = S * Jfd * C;
  const Mat6 Mn = C.inverse() * r.dmu_da * C, Mfdn = C.inverse() * Mfd * C;
  EXPECT_LT((Jn - Jfdn).norm(), 1e-6 * (1.0 + Jn.norm())) << "J\n" << Jn << "\nFD\n" << Jfdn;
  EXPECT_LT((Mn - Mfdn).norm(), 1e-6 * (1.0 + Mn.norm())) << "M\n" << Mn << "\nFD\n" << Mfdn;
}

TEST(LoadedRod, JacobianMatchesFiniteDifferencesWithGravity) {
  Heavy w = nitinol_2mm();
  w.p.u_rest = Vec3(0.3, -0.5, 1.0);
  const Vec3 g =
      Pose(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).linear().transpose() * Vec3(0, 0, -9.81);
  check_jacobian(w, g, vec6(0.3, -1.0, 2.0, 0.5, 1.5, -2.0));
  check_jacobian(cable(), g, vec6(-0.2, 4.0, -3.0, 10.0, -20.0, 5.0));
}

TEST(LoadedRod, GravityTermMatters) {
  // The loaded J differs from the gravity-free J of the same a (the −K J term is not dead code).
  const Heavy w = cable();
  const Vec6 a = denormalise(w.p, vec6(0, 1, 2, 0, 3, 1));
  const ForwardResult r0 = forward(w.p, a, loaded(w, Vec3::Zero()));
  const ForwardResult r1 = forward(w.p, a, loaded(w, Vec3(0, 0, -9.81)));
  ASSERT_TRUE(r0.ok && r1.ok);
  EXPECT_GT((r0.jacobian - r1.jacobian).norm(), 1e-3 * r0.jacobian.norm());
}

TEST(LoadedRod, AgreesWithCvodeReference) {
  // The sixth-order RKMK step against SUNDIALS CVODE (rtol 1e-11) on the same loaded equations:
  // tip pose, tip wrench, J, M and the energy.
  Heavy w = cable();
  const Vec3 g(1.0, -2.0, -9.5);
  const Vec6 a = denormalise(w.p, vec6(0.5, 2.0, -1.0, 3.0, 4.0, -6.0));
  const ForwardResult r = forward(w.p, a, loaded(w, g));
  ForwardOptions oc = loaded(w, g);
  oc.integrator = Integrator::kCvode;
  oc.rtol = 1e-11;
  oc.atol = 1e-13;
  const ForwardResult c = forward(w.p, a, oc);
  ASSERT_TRUE(r.ok && c.ok) << r.error << c.error;
  const double L = w.p.L;
  EXPECT_LT((r.tip.translation() - c.tip.translation()).norm(), 5e-7 * L);
  EXPECT_LT(geometry::log_so3(r.tip.linear().transpose() * c.tip.linear()).norm(), 2e-6);
  EXPECT_LT((r.jacobian - c.jacobian).norm(), 1e-5 * c.jacobian.norm());
  EXPECT_LT((r.dmu_da - c.dmu_da).norm(), 1e-5 * c.dmu_da.norm());
  EXPECT_NEAR(r.energy, c.energy, 1e-6 * std::abs(c.energy));
  EXPECT_EQ(r.stable, c.stable);
}

TEST(LoadedRod, SixthOrderConvergence) {
  // Doubling the step count divides the tip error by ≈ 2⁶ (CVODE at rtol 1e-12 as the truth).
  Heavy w = nitinol_2mm();
  const Vec3 g(0.0, 3.0, -9.3);
  const Vec6 a = denormalise(w.p, vec6(0.4, -1.5, 2.0, 1.0, 3.0, -2.0));
  ForwardOptions oc = loaded(w, g);
  oc.integrator = Integrator::kCvode;
  oc.rtol = 1e-12;
  oc.atol = 1e-14;
  const ForwardResult ref = forward(w.p, a, oc);
  ASSERT_TRUE(ref.ok);
  auto err = [&](int n) {
    const ForwardResult r = forward(w.p, a, loaded(w, g, n));
    return (r.tip.translation() - ref.tip.translation()).norm();
  };
  const double e8 = err(8), e16 = err(16);
  EXPECT_GT(e8 / e16, 40.0) << e8 << " " << e16;  // 2⁶ = 64, 2⁴ = 16
}

TEST(LoadedRod, GravityFreeConservedQuantities) {
  // Without weight: world force, world moment, |f|², τ·f, H = Σ τ_i²/(2c_i) + f1 (straight rest shape).
  const Heavy w = nitinol_3mm_910();
  const Vec6 a = denormalise(w.p, vec6(0.4, -1.2, 2.5, 1.0, -3.0, 2.0));
  const ForwardResult r = forward(w.p, a, loaded(w, Vec3::Zero(), 400));
  ASSERT_TRUE(r.ok);
  const Mat3 R = r.tip.linear();
  const Vec3 p = r.tip.translation();
  const Vec3 tL = r.tip_wrench.head<3>(), fL = r.tip_wrench.tail<3>();
  const Vec3 t0 = a.head<3>(), f0 = a.tail<3>();
  EXPECT_LT((R * fL - f0).norm(), 1e-9 * f0.norm());
  EXPECT_LT((R * tL + p.cross(R * fL) - t0).norm(), 1e-9 * (t0.norm() + f0.norm() * w.p.L));
  EXPECT_NEAR(fL.squaredNorm(), f0.squaredNorm(), 1e-9 * f0.squaredNorm());
  EXPECT_NEAR(tL.dot(fL), t0.dot(f0), 1e-9 * t0.norm() * f0.norm());
  auto H = [&](const Vec3& t, const Vec3& f) {
    return 0.5 * t.cwiseProduct(w.p.c.cwiseInverse()).dot(t) + f(0);
  };
  EXPECT_NEAR(H(tL, fL), H(t0, f0), 1e-9 * std::abs(H(t0, f0)) + 1e-12);
}

TEST(LoadedRod, WorldForceAndMomentBalanceUnderGravity) {
  // The base reaction equals the tip wrench plus the wire's weight (force) and the moments
  // balance about the base point: R(L)μ_f(L) + w·L = a_f;  a_τ = R τ(L) + p × R f(L) + ∫ p × w dt.
  const Heavy w = cable();
  const Vec3 g(1.0, -2.0, -9.5);
  const Vec6 a = denormalise(w.p, vec6(0.5, 2.0, -1.0, 3.0, 4.0, -6.0));
  ForwardOptions o = loaded(w, g, 400);
  o.points = 401;
  const ForwardResult r = forward(w.p, a, o);
  ASSERT_TRUE(r.ok);
  const Vec3 wl = w.rho_a * g;
  const Mat3 R = r.tip.linear();
  const Vec3 f_tip = R * r.tip_wrench.tail<3>();
  EXPECT_LT((a.tail<3>() - (f_tip + wl * w.p.L)).norm(), 1e-9 * a.tail<3>().norm());
  // ∫ p dt by Simpson on the 401 nodes.
  Vec3 int_p = Vec3::Zero();
  const double h = w.p.L / 400;
  for (int i = 0; i <= 400; ++i) int_p += (i == 0 || i == 400 ? 1.0 : (i % 2 ? 4.0 : 2.0)) * r.points[i];
  int_p *= h / 3.0;
  const Vec3 m = R * r.tip_wrench.head<3>() + r.tip.translation().cross(f_tip) + int_p.cross(wl);
  EXPECT_LT((a.head<3>() - m).norm(), 1e-8 * a.head<3>().norm());
}

TEST(LoadedRod, HorizontalCantileverMatchesBeamFormula) {
  // Clamped base, horizontal; free tip: find a with μ(L) = 0 by Newton on M(L). Small gravity
  // number → tip deflection w L⁴/(8 EI), base force w L (exact), base moment w L²/2.
  Heavy w = nitinol_2mm(0.2);  // γ = 0.0116
  const Vec3 g(0, 0, -9.81);   // base frame = world (x horizontal, z up)
  const double wl = w.rho_a * 9.81;
  Vec6 a = Vec6::Zero();
  ForwardOptions o = loaded(w, g, 200);
  o.stability = false;
  for (int it = 0; it < 10; ++it) {
    const ForwardResult r = forward(w.p, a, o);
    a -= r.dmu_da.partialPivLu().solve(r.tip_wrench);
  }
  const ForwardResult r = forward(w.p, a, o);
  EXPECT_LT(r.tip_wrench.norm(), 1e-12);
  EXPECT_NEAR(a(5), -wl * w.p.L, 1e-12);  // the wire pulls the base down with its weight
  const double delta = wl * std::pow(w.p.L, 4) / (8 * w.p.c(1));
  const double gamma = wl * std::pow(w.p.L, 3) / w.p.c(1);
  EXPECT_NEAR(-r.tip.translation()(2), delta, 0.01 * gamma * delta + 1e-9);
  EXPECT_NEAR(a(1), wl * w.p.L * w.p.L / 2, 0.01 * gamma * wl * w.p.L * w.p.L / 2);  // τ2: moment about y
  EXPECT_NEAR(r.tip.translation()(1), 0.0, 1e-14);
  // Energy for small deflection: elastic ∫ M²/(2c) = w²L⁵/(40c) with M(t) = w(L − t)²/2; the
  // load's potential −∫ w·p = w ∫ z dt = −w²L⁵/(20c) (beam deflection z(t)); E = −w²L⁵/(40c).
  const double e_closed = -wl * wl * std::pow(w.p.L, 5) / (40.0 * w.p.c(1));
  EXPECT_NEAR(r.energy, e_closed, 0.02 * std::abs(e_closed));
}

TEST(LoadedRod, GravityInBaseFrameFollowsBaseOrientation) {
  const Pose base(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()));  // wire x points down
  const Vec3 g = gravity_in_base(base, Vec3(0, 0, -9.81));
  EXPECT_NEAR(g(0), 9.81, 1e-12);
  // Hanging wire: free tip means a = weight along +x (the wire pulls the base down).
  Heavy w = cable();
  w.p.u_rest.setZero();
  const Vec6 a = vec6(0, 0, 0, w.rho_a * 9.81 * w.p.L, 0, 0);
  ForwardOptions o = loaded(w, g);
  o.stability = false;
  const ForwardResult r = forward(w.p, a, o);
  ASSERT_TRUE(r.ok);
  EXPECT_LT(r.tip_wrench.norm(), 1e-12);
  EXPECT_NEAR(r.tip.translation()(0), w.p.L, 1e-12);
  EXPECT_TRUE(r.singular);  // axial load, straight: the symmetric (singular) set survives
}

TEST(LoadedRod, WeightlessLimitIsTheWeightlessModel) {
  // Zero load takes exactly the weightless path (bit for bit); a vanishing load gives the same
  // J, det J profile and verdict to round-off, and positions to the integrators' error.
  const Heavy w = nitinol_2mm(0.63);
  const Vec6 a = vec6(0, 0, -0.171, 0, -2.979, 0);  // the hairpin of issue 13
  ForwardOptions o0;
  o0.points = 50;
  const ForwardResult r0 = forward(w.p, a, o0);
  ForwardOptions oz = o0;
  oz.load = Vec3::Zero();
  const ForwardResult rz = forward(w.p, a, oz);
  ASSERT_TRUE(r0.ok && rz.ok);
  EXPECT_EQ(r0.jacobian, rz.jacobian);
  EXPECT_EQ(r0.det, rz.det);
  EXPECT_EQ(r0.tip.matrix(), rz.tip.matrix());
  ForwardOptions oe = o0;
  oe.load = Vec3(0, 0, -1e-14);
  const ForwardResult re = forward(w.p, a, oe);
  ASSERT_TRUE(re.ok) << re.error;
  EXPECT_EQ(re.steps, r0.steps);
  EXPECT_EQ(re.stable, r0.stable);
  EXPECT_LT((re.jacobian - r0.jacobian).norm(), 1e-10 * r0.jacobian.norm());
  ASSERT_EQ(re.det.size(), r0.det.size());
  for (std::size_t i = 1; i < r0.det.size(); ++i)
    EXPECT_NEAR(re.det[i], r0.det[i], 1e-9 * std::abs(r0.det[i]) + 1e-300) << i;
  EXPECT_LT((re.tip.translation() - r0.tip.translation()).norm(), 5e-7 * w.p.L);
  EXPECT_NEAR(re.energy, r0.energy, 1e-7 * r0.energy);
}

TEST(LoadedRod, HairpinIsStableWithAndWithoutGravity) {
  // Issue 13: a Nitinol 2 mm × 630 mm hairpin in the horizontal plane (tip 0.2 m to the side,
  // turned back by 180°) is stable (energy Hessian, stability_oracle_test); the loaded model
  // must say so for gravity off, vanishing, and on in the base frame's −z.
  const Heavy w = nitinol_2mm(0.63);
  const Vec6 a = vec6(0, 0, -0.171, 0, -2.979, 0);
  for (const Vec3& g : {Vec3(0, 0, 0), Vec3(0, 0, -1e-9), Vec3(0, 0, -9.81)}) {
    ForwardOptions o = loaded(w, g);
    const ForwardResult r = forward(w.p, a, o);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_TRUE(r.stable) << "g = " << g.transpose();
  }
}

TEST(LoadedRod, EulerColumnUnderLoadAlongTheTangent) {
  // Euler's clamped column with gravity: a tiny load changes the conjugate point only slightly
  // (t* = 2π√(c3/F) in the weightless limit) and the same sign test finds it.
  Heavy w = nitinol_2mm();
  w.p.c(1) = 0.08;
  const double F = 4.0;
  const double t_star = 2 * std::numbers::pi * std::sqrt(w.p.c(2) / F);
  ForwardOptions o = loaded(w, Vec3(1e-6, 0, 0), 400);
  const ForwardResult r = forward(w.p, vec6(0, 0, 0, -F, 1e-4 * F, 0), o);
  ASSERT_TRUE(r.ok);
  EXPECT_FALSE(r.stable);
  ASSERT_FALSE(r.conjugate_points.empty());
  EXPECT_NEAR(r.conjugate_points.front(), t_star, 1e-3 * t_star);
}

TEST(LoadedRod, RejectsBadInput) {
  const Heavy w = cable();
  ForwardOptions o = loaded(w, Vec3(0, 0, -9.81));
  o.load(0) = std::nan("");
  EXPECT_FALSE(forward(w.p, Vec6::Zero(), o).ok);
  ForwardOptions o4 = loaded(w, Vec3(0, 0, -9.81));
  o4.integrator = Integrator::kLieRk4;
  const ForwardResult r4 = forward(w.p, Vec6::Zero(), o4);
  EXPECT_FALSE(r4.ok);
  EXPECT_FALSE(r4.error.empty());
  EXPECT_FALSE(forward(w.p, Vec6::Constant(NAN), loaded(w, Vec3(0, 0, -9.81))).ok);
}

}  // namespace
}  // namespace ftwire::rod
