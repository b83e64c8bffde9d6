// Stability: classical conjugate points (Euler's clamped column, Greenhill's clamped twisted
// rod) to 1e-6 relative, the first-steps rule, stable/unstable around a conjugate point, and
// agreement of the two integrators.
#include "ftwire/rod/stability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::rod {
namespace {

// Euler: the straight column is in the singular set (det J ≡ 0), so the conjugate point is
// taken on the column perturbed by a tiny transverse force f2 = ε·c2/L² (ε = 1e-6), which
// selects the c3 bending plane; with c2 = 2 c3 that plane buckles first, at
// t* = 2π √(c3/F) (clamped–clamped column of length t*).
TEST(RodStability, EulerClampedColumn) {
  WireParams p;
  p.c = Vec3(0.042, 0.11, 0.055);
  p.L = 1.0;
  for (double ts : {0.3, 0.55, 0.7}) {
    const double F = 4 * M_PI * M_PI * p.c(2) / (ts * ts);
    Vec6 a = Vec6::Zero();
    a(3) = -F;
    a(4) = 1e-6 * p.c(1) / (p.L * p.L);
    ForwardOptions o;
    o.points = 2;
    o.steps = 800;
    for (Integrator integ : {Integrator::kLieRk4, Integrator::kCvode}) {
      o.integrator = integ;
      o.rtol = 1e-11;
      o.atol = 1e-13;
      const ForwardResult r = forward(p, a, o);
      ASSERT_TRUE(r.ok) << r.error;
      EXPECT_FALSE(r.singular);
      EXPECT_FALSE(r.stable);
      ASSERT_FALSE(r.conjugate_points.empty());
      EXPECT_NEAR(r.conjugate_points.front() / ts, 1.0, 1e-6) << ts;
    }
    // Shorter than t*: stable.
    WireParams shorter = p;
    shorter.L = 0.95 * ts;
    EXPECT_TRUE(forward(shorter, a, o).stable);
  }
}

// Greenhill: isotropic rod (c2 = c3) under twisting moment M is first unstable at
// M t*/c2 = 8.98682 (= 2 × the first root of tan x = x), perturbed by a tiny bending torque.
TEST(RodStability, GreenhillClampedTwistedRod) {
  WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 1.0;
  const double x1 = 4.493409457909064;  // first positive root of tan x = x
  for (double ts : {0.4, 0.7}) {
    const double M = 2 * x1 * p.c(1) / ts;
    Vec6 a = Vec6::Zero();
    a(0) = M;
    a(1) = 1e-6 * p.c(1) / p.L;
    ForwardOptions o;
    o.points = 2;
    o.steps = 800;
    const ForwardResult r = forward(p, a, o);
    ASSERT_TRUE(r.ok);
    EXPECT_FALSE(r.stable);
    ASSERT_FALSE(r.conjugate_points.empty());
    EXPECT_NEAR(r.conjugate_points.front() / ts, 1.0, 1e-6) << ts;
    EXPECT_NEAR(M * r.conjugate_points.front() / p.c(1), 8.98682, 1e-5 * 8.98682);
    WireParams shorter = p;
    shorter.L = 0.95 * ts;
    EXPECT_TRUE(forward(shorter, a, o).stable);
  }
}

// First-steps rule: every kept sample of det Ĵ on a random set of moderately loaded wrenches
// starts positive, with the default step count, and the default result agrees with a 4× finer
// run (no spurious roots from the base).
TEST(RodStability, FirstStepsRuleAndResolution) {
  WireParams p;
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int unstable = 0;
  for (int i = 0; i < 200; ++i) {
    Vec6 ah;
    for (int j = 0; j < 3; ++j) ah(j) = 8.0 * u(g);
    for (int j = 3; j < 6; ++j) ah(j) = 40.0 * u(g);
    const Vec6 a = denormalise(p, ah);
    ForwardOptions o;
    o.points = 2;
    const ForwardResult r = forward(p, a, o);
    ASSERT_TRUE(r.ok);
    const double t_skip = stability_skip(load_scale(p, a)) * p.L;
    for (std::size_t k = 0; k < r.det.size(); ++k) {
      if (r.det_t[k] >= t_skip) {
        EXPECT_GT(r.det[k], 0.0) << "first kept sample must be positive, i=" << i;
        break;
      }
    }
    o.steps = 4 * r.steps;
    const ForwardResult fine = forward(p, a, o);
    EXPECT_EQ(r.stable, fine.stable) << i;
    // The first conjugate point decides stability; later roots (e.g. close pairs) may be
    // resolved differently by different grids.
    ASSERT_EQ(r.conjugate_points.empty(), fine.conjugate_points.empty()) << i;
    if (!r.conjugate_points.empty()) {
      EXPECT_NEAR(r.conjugate_points.front(), fine.conjugate_points.front(), 1e-5 * p.L);
    }
    unstable += r.stable ? 0 : 1;
  }
  // The sample must exercise both outcomes.
  EXPECT_GT(unstable, 10);
  EXPECT_LT(unstable, 190);
}

TEST(RodStability, DimensionlessDeterminantIsScaleFree) {
  // Scaling c by s and the wrench by s leaves the shape and det Ĵ unchanged.
  WireParams p;
  Vec6 a;
  a << 0.05, -0.1, 0.2, -1.0, 0.5, 0.3;
  ForwardOptions o;
  o.points = 2;
  const ForwardResult r1 = forward(p, a, o);
  WireParams q = p;
  q.c *= 7.0;
  const ForwardResult r2 = forward(q, 7.0 * a, o);
  ASSERT_EQ(r1.det.size(), r2.det.size());
  for (std::size_t k = 0; k < r1.det.size(); ++k) {
    EXPECT_NEAR(r1.det[k], r2.det[k], 1e-12 * std::abs(r1.det[k]) + 1e-300);
  }
  EXPECT_NEAR(r1.min_singular, r2.min_singular, 1e-12);
}

}  // namespace
}  // namespace ftwire::rod
