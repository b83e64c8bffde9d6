// Forward model: closed forms (planar elastica), invariants (conservation laws, orthonormal
// frames), J(t) against central finite differences, integrator agreement and order, bad input.
#include "ftwire/rod/forward.hpp"

#include <gtest/gtest.h>

#include <boost/math/special_functions/ellint_1.hpp>
#include <boost/math/special_functions/ellint_2.hpp>
#include <boost/math/special_functions/jacobi_elliptic.hpp>
#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/stability.hpp"

namespace ftwire::rod {
namespace {

WireParams nitinol() {
  WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  return p;
}

Vec6 wrench(double t1, double t2, double t3, double f1, double f2, double f3) {
  Vec6 a;
  a << t1, t2, t3, f1, f2, f3;
  return a;
}

/// Strongly bent and twisted base wrenches (dimensionless loads up to ~60).
std::vector<Vec6> hard_wrenches() {
  return {wrench(0.3, -0.2, 0.4, -2.0, 1.0, 0.7), wrench(-0.06, 0.35, 0.63, -3.3, 0.7, -0.36),
          wrench(-0.09, -0.67, -0.42, -4.2, 0.37, 3.6), wrench(0.2, 0.05, -0.1, 1.5, -0.3, 0.2)};
}

// ------------------------------------------------------------------ planar elastica
/// Closed form of the planar elastica with base wrench (0, 0, τ3, f1, f2, 0): the tangent angle θ
/// obeys c3 θ'' = P sin(θ − φ), (P cos φ, P sin φ) = (f1, f2) (the world force). With
/// χ = θ − φ − π this is the pendulum c3 χ'' = −P sin χ, solved (k < 1, oscillating) by
/// sin(χ/2) = k sn(λt + s0, k), λ = √(P/c3). Positions from ∫ cos χ = t − (2/λ)[u − E(am u)]
/// and ∫ sin χ = (2k/λ)(cn s0 − cn u), u = λt + s0.
struct Elastica {
  double c3, P, phi, lambda, k, s0, K, E;
  Elastica(double c3_, const Vec6& a) : c3(c3_) {
    P = std::hypot(a(3), a(4));
    phi = std::atan2(a(4), a(3));
    lambda = std::sqrt(P / c3);
    const double chi0 = std::remainder(-phi - M_PI, 2.0 * M_PI);
    const double dchi0 = a(2) / c3;
    k = std::sqrt(std::pow(std::sin(chi0 / 2), 2) + dchi0 * dchi0 / (4 * lambda * lambda));
    K = boost::math::ellint_1(k);
    E = boost::math::ellint_2(k);
    const double alpha = std::asin(std::clamp(std::sin(chi0 / 2) / k, -1.0, 1.0));
    const double F = boost::math::ellint_1(k, alpha);
    s0 = dchi0 >= 0 ? F : 2 * K - F;
  }
  /// Jacobi epsilon E(am u, k) for any u.
  double epsilon(double u) const {
    const double m = std::round(u / (2 * K));
    const double r = u - 2 * m * K;
    const double sn = boost::math::jacobi_sn(k, r);
    return 2 * m * E + boost::math::ellint_2(k, std::asin(std::clamp(sn, -1.0, 1.0)));
  }
  double theta(double t) const {
    const double sn = boost::math::jacobi_sn(k, lambda * t + s0);
    return 2 * std::asin(std::clamp(k * sn, -1.0, 1.0)) + phi + M_PI;
  }
  Vec3 position(double t) const {
    const double u = lambda * t + s0;
    const double X = t - (2 / lambda) * ((u - epsilon(u)) - (s0 - epsilon(s0)));
    const double Y = (2 * k / lambda) * (boost::math::jacobi_cn(k, s0) - boost::math::jacobi_cn(k, u));
    // tangent = −(cos χ, sin χ) rotated by φ
    const double c = std::cos(phi);
    const double s = std::sin(phi);
    return {-(X * c - Y * s), -(X * s + Y * c), 0.0};
  }
};

TEST(RodForward, PlanarElasticaMatchesJacobiEllipticClosedForm) {
  const WireParams p = nitinol();
  for (const Vec6& a : {wrench(0, 0, 0.597, -2.0, 0.0, 0), wrench(0, 0, 0.5, -2.0, 0.6, 0),
                        wrench(0, 0, 0.05, -1.0, 0.5, 0)}) {
    const Elastica ref(p.c(2), a);
    ASSERT_LT(ref.k, 1.0);
    for (Integrator integ : {Integrator::kLieRk4, Integrator::kCvode}) {
      ForwardOptions o;
      o.points = 41;
      o.frames = true;
      o.integrator = integ;
      o.rtol = 1e-11;
      o.atol = 1e-13;
      const ForwardResult r = forward(p, a, o);
      ASSERT_TRUE(r.ok) << r.error;
      double err_p = 0.0;
      double err_th = 0.0;
      for (int i = 0; i < o.points; ++i) {
        const double t = p.L * i / (o.points - 1);
        err_p = std::max(err_p, (r.points[static_cast<std::size_t>(i)] - ref.position(t)).norm());
        const Mat3& R = r.frames[static_cast<std::size_t>(i)];
        const double th = std::atan2(R(1, 0), R(0, 0));
        err_th = std::max(err_th, std::abs(std::remainder(th - ref.theta(t), 2 * M_PI)));
        EXPECT_NEAR(r.points[static_cast<std::size_t>(i)].z(), 0.0, 1e-14);
      }
      const double tol = integ == Integrator::kCvode ? 1e-8 : 1e-7;
      EXPECT_LT(err_p, tol * p.L) << "k=" << ref.k;
      EXPECT_LT(err_th, tol * 10) << "k=" << ref.k;
    }
  }
}

// ------------------------------------------------------------------ conservation laws
struct Invariants {
  Vec3 world_force;
  Vec3 world_moment;
  double f2;
  double tau_dot_f;
  double hamiltonian;
};
Invariants invariants(const WireParams& p, const Pose& q, const Vec6& mu) {
  const Mat3 R = q.linear();
  const Vec3 tau = mu.head<3>();
  const Vec3 f = mu.tail<3>();
  Invariants v;
  v.world_force = R * f;
  v.world_moment = R * tau + q.translation().cross(R * f);
  v.f2 = f.squaredNorm();
  v.tau_dot_f = tau.dot(f);
  // With rest curvature û: H = ½ τᵀKτ + û·τ + f1 (reduces to Σ τ_i²/(2c_i) + f1 for û = 0).
  v.hamiltonian = 0.5 * tau.cwiseProduct(p.c.cwiseInverse()).dot(tau) + p.u_rest.dot(tau) + f(0);
  return v;
}

TEST(RodForward, ConservationLawsAlongTheRod) {
  for (bool curved : {false, true}) {
    WireParams p = nitinol();
    if (curved) p.u_rest = Vec3(0.5, -2.0, 3.0);
    for (const Vec6& a : hard_wrenches()) {
      const Invariants v0 = invariants(p, Pose::Identity(), a);
      for (double frac : {0.25, 0.5, 0.75, 1.0}) {
        WireParams pt = p;
        pt.L = frac * p.L;  // the prefix [0, t] of the rod is a rod of length t
        ForwardOptions o;
        o.points = 2;
        o.steps = 400;
        o.stability = false;
        o.jacobian = false;
        const ForwardResult r = forward(pt, a, o);
        ASSERT_TRUE(r.ok);
        const Invariants v = invariants(p, r.tip, r.tip_wrench);
        const double fs = a.tail<3>().norm();
        // RK4 conserves them to its truncation error (~1e-8 relative at 400 steps here); a wrong
        // term in the ODEs breaks them at O(1).
        const double tol = 1e-7;
        EXPECT_NEAR((v.world_force - v0.world_force).norm(), 0.0, tol * fs);
        EXPECT_NEAR((v.world_moment - v0.world_moment).norm(), 0.0, tol * (fs * p.L + a.head<3>().norm()));
        EXPECT_NEAR(v.f2, v0.f2, tol * fs * fs);
        EXPECT_NEAR(v.tau_dot_f, v0.tau_dot_f, tol * fs * (a.head<3>().norm() + fs * p.L));
        EXPECT_NEAR(v.hamiltonian, v0.hamiltonian, tol * (fs + a.head<3>().squaredNorm() / p.c(1)));
      }
    }
  }
}

// ------------------------------------------------------------------ J(t) vs finite differences
TEST(RodForward, JacobianMatchesCentralFiniteDifferencesOfTheLog) {
  const WireParams p = nitinol();
  for (const Vec6& a : hard_wrenches()) {
    for (double frac : {0.2, 0.5, 0.8, 1.0}) {
      WireParams pt = p;
      pt.L = frac * p.L;
      ForwardOptions o;
      o.points = 2;
      o.steps = 600;
      o.stability = false;
      o.self_intersection = false;
      const ForwardResult r = forward(pt, a, o);
      ASSERT_TRUE(r.ok);
      Mat6 fd;
      const Vec6 sa = denormalise(p, Vec6::Ones());  // natural wrench scales
      for (int j = 0; j < 6; ++j) {
        const double d = 1e-5 * sa(j);
        Vec6 ap = a;
        Vec6 am = a;
        ap(j) += d;
        am(j) -= d;
        const Pose qp = forward(pt, ap, o).tip;
        const Pose qm = forward(pt, am, o).tip;
        fd.col(j) =
            (geometry::log_se3(r.tip.inverse() * qp) - geometry::log_se3(r.tip.inverse() * qm)) / (2 * d);
      }
      const Mat6 e = dimensionless_jacobian(p, fd - r.jacobian);
      EXPECT_LT(e.norm(), 1e-7 * dimensionless_jacobian(p, r.jacobian).norm() + 1e-9) << "t/L=" << frac;
    }
  }
}

TEST(RodForward, PointJacobiansArePositionBlocksOfJ) {
  const WireParams p = nitinol();
  const Vec6 a = hard_wrenches()[0];
  ForwardOptions o;
  o.points = 11;
  o.point_jacobians = true;
  o.frames = true;
  const ForwardResult r = forward(p, a, o);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.point_jacobians.size(), 11u);
  const Eigen::Matrix<double, 3, 6> tip = r.tip.linear() * r.jacobian.bottomRows<3>();
  EXPECT_NEAR((r.point_jacobians.back() - tip).norm(), 0.0, 1e-12 * tip.norm());
  EXPECT_NEAR(r.point_jacobians.front().norm(), 0.0, 0.0);
}

// ------------------------------------------------------------------ frames, integrators
TEST(RodForward, FramesStayOrthonormal) {
  const WireParams p = nitinol();
  ForwardOptions o;
  o.points = 2001;  // 2000 steps on a strongly twisted shape
  o.frames = true;
  o.stability = false;
  o.self_intersection = false;
  const ForwardResult r = forward(p, wrench(2.0, 0.3, -0.4, -1.0, 2.0, 0.5), o);
  ASSERT_TRUE(r.ok);
  for (const Mat3& R : r.frames) {
    EXPECT_LT((R.transpose() * R - Mat3::Identity()).norm(), 1e-13);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-13);
  }
  // Unit-speed centreline: consecutive points ≤ the arc step apart.
  for (std::size_t i = 1; i < r.points.size(); ++i) {
    EXPECT_LE((r.points[i] - r.points[i - 1]).norm(), p.L / 2000 * (1 + 1e-12));
  }
}

TEST(RodForward, LieRk4IsFourthOrderAndAgreesWithCvode) {
  const WireParams p = nitinol();
  for (const Vec6& a : hard_wrenches()) {
    ForwardOptions o;
    o.points = 2;
    o.stability = false;
    o.self_intersection = false;
    o.integrator = Integrator::kCvode;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    const ForwardResult ref = forward(p, a, o);
    ASSERT_TRUE(ref.ok) << ref.error;
    o.integrator = Integrator::kLieRk4;
    double prev = 0.0;
    for (int n : {100, 200, 400}) {
      o.steps = n;
      const ForwardResult r = forward(p, a, o);
      const double e = geometry::pose_error(ref.tip, r.tip).translation_m;
      if (prev > 0.0) {
        EXPECT_GT(prev / e, 12.0) << "n=" << n;  // 2⁴ = 16 for a 4th-order method
      }
      prev = e;
    }
    // Default step rule: ≤ 1e-6·L at the tip (README error table).
    o.steps = 0;
    const ForwardResult r = forward(p, a, o);
    const auto e = geometry::pose_error(ref.tip, r.tip);
    EXPECT_LT(e.translation_m, 1e-6 * p.L);
    EXPECT_LT(e.rotation_rad, 1e-5);
    EXPECT_LT(dimensionless_jacobian(p, r.jacobian - ref.jacobian).norm(),
              1e-5 * dimensionless_jacobian(p, ref.jacobian).norm());
  }
}

TEST(RodForward, LieRk6IsSixthOrder) {
  const WireParams p = nitinol();
  for (const Vec6& a : hard_wrenches()) {
    ForwardOptions o;
    o.points = 2;
    o.stability = false;
    o.self_intersection = false;
    o.integrator = Integrator::kCvode;
    o.rtol = 1e-12;
    o.atol = 1e-14;
    const ForwardResult ref = forward(p, a, o);
    ASSERT_TRUE(ref.ok) << ref.error;
    o.integrator = Integrator::kLieRk6;
    double prev = 0.0;
    for (int n : {40, 80}) {
      o.steps = n;
      const double e = geometry::pose_error(ref.tip, forward(p, a, o).tip).translation_m;
      if (prev > 0.0) {
        EXPECT_GT(prev / e, 40.0) << "n=" << n;  // 2⁶ = 64 for a 6th-order method, 16 for 4th
      }
      prev = e;
    }
  }
}

// The default path (integrator and step rule) against CVODE at rtol 1e-10 on strongly bent and
// twisted wrenches, at every output point, within the tolerance documented in forward.hpp.
TEST(RodForward, DefaultFixedStepPathMatchesCvodeOnHardWrenches) {
  const WireParams p = nitinol();
  std::vector<Vec6> ws = hard_wrenches();
  ws.push_back(wrench(2.0, 0.3, -0.4, -1.0, 2.0, 0.5));  // strongly twisted
  ws.push_back(wrench(0.03, 0.1, 0.05, -0.6, 0.4, -0.2));
  for (const Vec6& a : ws) {
    ForwardOptions o;
    o.points = 100;
    o.self_intersection = false;
    const ForwardResult r = forward(p, a, o);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.steps, default_steps(p, a));
    ForwardOptions c = o;
    c.integrator = Integrator::kCvode;
    c.rtol = 1e-10;
    c.atol = 1e-12;
    c.frames = true;
    c.stability = false;
    c.steps = 99 * 8;
    const ForwardResult ref = forward(p, a, c);
    ASSERT_TRUE(ref.ok) << ref.error;
    ASSERT_EQ(r.points.size(), ref.points.size());
    double err_p = 0.0;
    for (std::size_t k = 0; k < r.points.size(); ++k)
      err_p = std::max(err_p, (r.points[k] - ref.points[k]).norm());
    EXPECT_LT(err_p, 5e-7 * p.L) << a.transpose();
    EXPECT_LT(geometry::pose_error(ref.tip, r.tip).rotation_rad, 2e-6) << a.transpose();
    EXPECT_LT(dimensionless_jacobian(p, r.jacobian - ref.jacobian).norm(),
              1e-6 * dimensionless_jacobian(p, ref.jacobian).norm())
        << a.transpose();
    // Frames on the aligned grid of the default path as well.
    ForwardOptions f = o;
    f.frames = true;
    f.stability = false;
    const ForwardResult rf = forward(p, a, f);
    ASSERT_TRUE(rf.ok);
    double err_r = 0.0;
    for (std::size_t k = 0; k < rf.frames.size(); ++k) {
      err_r = std::max(err_r, (rf.frames[k] - ref.frames[k]).norm());
    }
    EXPECT_LT(err_r, 2e-6) << a.transpose();
  }
}

// ------------------------------------------------------------------ singular set, bad input
TEST(RodForward, SingularSet) {
  const WireParams p = nitinol();
  for (const Vec6& a : {wrench(0, 0, 0, 0, 0, 0), wrench(0.1, 0, 0, 0, 0, 0), wrench(0, 0, 0, -1.0, 0, 0),
                        wrench(0.05, 0, 0, 2.0, 0, 0)}) {
    EXPECT_TRUE(is_singular(p, a));
    const ForwardResult r = forward(p, a);
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE(r.singular);
    EXPECT_FALSE(r.stable);
    // Straight wire: the axial row of J vanishes identically, det J ≡ 0.
    EXPECT_NEAR(r.jacobian.row(3).norm(), 0.0, 1e-12 * r.jacobian.norm());
    for (double d : r.det) {
      EXPECT_NEAR(d, 0.0, 1e-12);
    }
    EXPECT_NEAR(r.points.back().x(), p.L, 1e-12);
  }
  for (const Vec6& a : {wrench(0, 1e-3, 0, 0, 0, 0), wrench(0, 0, 0, 0, 0, 1e-3), hard_wrenches()[0]}) {
    EXPECT_FALSE(is_singular(p, a));
    EXPECT_FALSE(forward(p, a).singular);
  }
}

TEST(RodForward, BadInputsGiveErrorsNotCrashes) {
  const Vec6 a = hard_wrenches()[0];
  WireParams p = nitinol();
  p.c(1) = 0.0;
  EXPECT_FALSE(forward(p, a).ok);
  p = nitinol();
  p.L = -1.0;
  EXPECT_FALSE(forward(p, a).ok);
  p = nitinol();
  p.c(0) = std::nan("");
  EXPECT_FALSE(forward(p, a).ok);
  p = nitinol();
  Vec6 bad = a;
  bad(2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(forward(p, bad).ok);
  ForwardOptions o;
  o.points = 1;
  const ForwardResult r = forward(p, a, o);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.error.empty());
}

TEST(RodForward, SelfIntersectionOfALoop) {
  WireParams p = nitinol();
  p.radius = 0.001;
  // Pure bending torque τ3 = 2π c3 / L closes the wire into a full circle: the ends touch.
  const ForwardResult closed = forward(p, wrench(0, 0, 2 * M_PI * p.c(2) / p.L * 1.0, 0, 0, 0));
  ASSERT_TRUE(closed.ok);
  EXPECT_NEAR(closed.points.back().norm(), 0.0, 1e-6);
  EXPECT_TRUE(closed.self_intersecting);
  // Three quarters of a circle: gap of a chord ~0.4 L, no contact.
  const ForwardResult open = forward(p, wrench(0, 0, 1.5 * M_PI * p.c(2) / p.L, 0, 0, 0));
  EXPECT_FALSE(open.self_intersecting);
  // Four turns of the same circle lie on top of each other.
  const double k = 4 * 2 * M_PI / p.L;  // 4 turns
  const ForwardResult coil = forward(p, wrench(0.0, 0.0, k * p.c(2), 0, 0, 0));
  EXPECT_TRUE(coil.self_intersecting);
}

}  // namespace
}  // namespace ftwire::rod
