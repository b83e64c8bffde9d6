/// The model's stability verdict (det J sign test, with and without load) against an independent
/// oracle: the smallest eigenvalue of the energy Hessian of the discretised rod at the same
/// equilibrium (energy_hessian_oracle.hpp). Random stable and unstable equilibria, planar and
/// spatial, hairpins, near buckling, both Nitinol 2 mm presets, gravity in several directions.
///
/// Every equilibrium is made by the model itself: a base wrench a integrated to its tip b is an
/// equilibrium of the wire held at b, so no boundary value problem is solved. Disagreements are
/// allowed only within a band near the boundary, |λ_min/λ_straight| < kBand (the oracle's
/// normalised eigenvalue: 1 for the straight unloaded rod, 0 at the boundary; the discretisation
/// moves it by O(h²)); the test prints how many configurations were tried, how many are stable,
/// and how many disagree and how close to the boundary they are.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "energy_hessian_oracle.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::rod {
namespace {

constexpr int kSegments = 80;
constexpr double kBand = 0.03;

struct Case {
  const char* name;
  WireParams p;
  Vec3 load;  ///< N/m, base frame
  Vec6 a;
};

struct Verdicts {
  bool ok = false;
  bool model = false;
  double oracle = 0.0;  ///< normalised eigenvalue
  std::string error;
};

Verdicts judge(const Case& c) {
  Verdicts v;
  ForwardOptions o;
  o.points = 2 * kSegments + 1;  // every odd point is a segment midpoint of the oracle
  o.frames = true;
  o.self_intersection = true;
  o.load = c.load;
  const ForwardResult r = forward(c.p, c.a, o);
  if (!r.ok || r.singular || r.self_intersecting) {
    v.error = !r.ok ? r.error : "singular or self-intersecting";
    return v;
  }
  std::vector<Mat3> mid;
  for (int k = 0; k < kSegments; ++k) mid.push_back(r.frames[static_cast<std::size_t>(2 * k + 1)]);
  const test::EnergyHessianOracle oracle(c.p, c.load, kSegments);
  const test::OracleResult q = oracle.evaluate(mid, r.tip);
  if (!q.ok) {
    v.error = q.error;
    return v;
  }
  v.ok = true;
  v.model = r.stable;
  v.oracle = q.normalised();
  return v;
}

WireParams nitinol(double L) { return {Vec3(0.042, 0.055, 0.055), L, Vec3::Zero(), 0.001}; }
constexpr double kRhoA = 0.02026;  // kg/m, Nitinol 2 mm

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

TEST(StabilityOracle, OracleReproducesEulerBuckling) {
  // The oracle on its own: a straight column under compression F is stable below Euler's load of
  // the clamped–clamped rod (F < 4π² c/L², here with c3 < c2) and unstable above.
  WireParams p = nitinol(0.63);
  p.c(1) = 0.08;
  const double Fc = 4.0 * M_PI * M_PI * p.c(2) / (p.L * p.L);
  for (const double s : {0.8, 1.2}) {
    const Verdicts v = judge({"euler", p, Vec3::Zero(), vec6(0, 0, 0, -s * Fc, 1e-4 * Fc, 0)});
    ASSERT_TRUE(v.ok) << v.error;
    EXPECT_EQ(v.oracle > 0.0, s < 1.0) << "F/Fc = " << s << ", oracle " << v.oracle;
    EXPECT_EQ(v.model, s < 1.0) << "F/Fc = " << s;
  }
}

TEST(StabilityOracle, HairpinOfIssue13IsStableForBoth) {
  const WireParams p = nitinol(0.63);
  const Vec6 a = vec6(0, 0, -0.171, 0, -2.979, 0);
  for (const Vec3& g : {Vec3(0, 0, 0), Vec3(0, 0, -9.81), Vec3(0, -9.81, 0)}) {
    const Verdicts v = judge({"hairpin", p, kRhoA * g, a});
    ASSERT_TRUE(v.ok) << v.error;
    EXPECT_GT(v.oracle, kBand) << "g = " << g.transpose();
    EXPECT_TRUE(v.model) << "g = " << g.transpose();
  }
}

TEST(StabilityOracle, RandomEquilibriaAgreeOutsideTheBoundaryBand) {
  std::mt19937_64 rng(20261216);
  std::normal_distribution<double> n01(0.0, 1.0);
  const std::vector<Vec3> gravities = {Vec3::Zero(), Vec3(0, 0, -9.81), Vec3(9.81, 0, 0), Vec3(0, 6.9, -6.9),
                                       Vec3(-5.0, 3.0, 7.9)};
  std::vector<Case> cases;
  for (const double L : {0.63, 0.82}) {
    const WireParams p = nitinol(L);
    for (const Vec3& g : gravities) {
      for (int k = 0; k < 14; ++k) {
        const double spread = k < 5 ? 1.5 : (k < 10 ? 3.5 : 6.0);
        Vec6 ah;
        for (int i = 0; i < 6; ++i) ah(i) = spread * n01(rng);
        if (k % 3 == 0) ah(0) = ah(1) = ah(3) = ah(5) = 0.0;  // planar (x–y plane)
        cases.push_back({"random", p, kRhoA * g, denormalise(p, ah)});
      }
      // Hairpins and near-buckling columns in each gravity.
      cases.push_back({"hairpin", p, kRhoA * g, vec6(0, 0, -0.171, 0, -2.979, 0)});
      cases.push_back({"hairpin-3d", p, kRhoA * g, vec6(0.02, 0.05, -0.17, 0.1, -2.9, 0.4)});
      const double Fc = 4.0 * M_PI * M_PI * p.c(2) / (L * L);
      for (const double s : {0.6, 0.9, 1.1, 1.5})
        cases.push_back({"column", p, kRhoA * g, vec6(0, 0, 0, -s * Fc, 1e-3 * Fc, 2e-3 * Fc)});
    }
  }
  int tried = 0, stable = 0, disagree = 0, in_band = 0, skipped = 0;
  double worst = 0.0;
  for (const Case& c : cases) {
    const Verdicts v = judge(c);
    if (!v.ok) {
      ++skipped;
      continue;
    }
    ++tried;
    if (v.model) ++stable;
    if (std::abs(v.oracle) < kBand) ++in_band;
    if (v.model != (v.oracle > 0.0)) {
      ++disagree;
      worst = std::max(worst, std::abs(v.oracle));
      EXPECT_LT(std::abs(v.oracle), kBand)
          << c.name << " L = " << c.p.L << " load " << c.load.transpose() << " a " << c.a.transpose()
          << ": model " << v.model << ", oracle " << v.oracle;
    }
  }
  std::printf(
      "stability oracle: %d configurations (%d skipped: singular, self-intersecting or no discrete "
      "equilibrium), %d stable by the model, %d within the band |λ̃| < %.2f, %d disagreements "
      "(largest |λ̃| %.4f)\n",
      tried, skipped, stable, in_band, kBand, disagree, worst);
  EXPECT_GT(tried, 100);
  EXPECT_GT(stable, tried / 5);
  EXPECT_LT(stable, tried - tried / 5);
}

}  // namespace
}  // namespace ftwire::rod
