// Inverse problems: shooting round trip a → b → a, shape-fit round trip on synthetic noisy
// markers (ordered and unordered, cold and warm), bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::rod {
namespace {

Vec6 wrench(double t1, double t2, double t3, double f1, double f2, double f3) {
  Vec6 a;
  a << t1, t2, t3, f1, f2, f3;
  return a;
}

std::vector<Vec6> stable_wrenches() {
  return {wrench(0.02, -0.05, 0.08, -0.3, 0.2, 0.1), wrench(-0.01, 0.06, -0.04, 0.5, -0.1, 0.3),
          wrench(0.03, 0.1, 0.05, -0.6, 0.4, -0.2)};
}

TEST(RodShooting, RoundTripFromFivePercentSeed) {
  const WireParams p;
  std::mt19937_64 g(1);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const Vec6& a : stable_wrenches()) {
    ShootOptions so;
    so.forward.steps = 400;  // b and the solve use the same discretised model
    ForwardOptions fo;
    fo.steps = 400;
    const ForwardResult fr = forward(p, a, fo);
    ASSERT_TRUE(fr.ok);
    ASSERT_TRUE(fr.stable);
    Vec6 seed = a;
    for (int j = 0; j < 6; ++j) seed(j) *= 1.0 + 0.05 * n(g);
    const ShootResult s = shoot(p, fr.tip, seed, so);
    ASSERT_TRUE(s.converged) << s.error;
    EXPECT_LT(s.residual, 1e-10);
    EXPECT_LT(distance(p, s.a, a), 1e-7);
    EXPECT_TRUE(s.stable);
    EXPECT_LE(s.iterations, 10);
  }
}

TEST(RodShooting, BadInputs) {
  const WireParams p;
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.5, 0.1, 0.0);
  EXPECT_FALSE(shoot(p, b, Vec6::Constant(std::nan(""))).converged);
  Pose sheared = b;
  sheared.linear()(0, 1) = 0.5;
  EXPECT_FALSE(shoot(p, sheared, stable_wrenches()[0]).error.empty());
  WireParams bad = p;
  bad.L = 0.0;
  EXPECT_FALSE(shoot(bad, b, stable_wrenches()[0]).error.empty());
}

/// Markers at fixed arc lengths of the model wire for a, with Gaussian noise σ (m).
std::vector<Vec3> synthetic_markers(const WireParams& p, const Vec6& a, double sigma, std::mt19937_64& g) {
  ForwardOptions o;
  o.points = 11;
  o.steps = 400;
  const ForwardResult r = forward(p, a, o);
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<Vec3> m;
  for (const Vec3& x : r.points) m.push_back(x + Vec3(n(g), n(g), n(g)));
  return m;
}

TEST(RodShapeFit, RoundTripOnNoisyMarkers) {
  const WireParams p;
  std::mt19937_64 g(3);
  const std::vector<Vec6> truths = {wrench(0.02, -0.05, 0.08, -0.3, 0.2, 0.1),
                                    wrench(-0.05, 0.3, 0.5, -3.0, 0.7, -0.3),
                                    wrench(-0.09, -0.5, -0.4, -3.5, 0.3, 3.0)};
  for (const Vec6& a : truths) {
    for (bool ordered : {true, false}) {
      std::vector<Vec3> m = synthetic_markers(p, a, 0.0, g);
      if (!ordered) std::shuffle(m.begin() + 1, m.end(), g);
      FitOptions o;
      o.ordered = ordered;
      const FitResult exact = fit_shape(p, m, o);
      ASSERT_TRUE(exact.ok) << exact.error;
      EXPECT_LT(exact.rms, 2e-5) << "noise-free markers must be matched; truth " << a.transpose()
                                 << " ordered " << ordered << " got " << exact.a.transpose();
      // Noise σ = 1 mm: the residual is at the noise level and the shape error is small.
      std::vector<Vec3> noisy = synthetic_markers(p, a, 1e-3, g);
      if (!ordered) std::shuffle(noisy.begin() + 1, noisy.end(), g);
      const FitResult r = fit_shape(p, noisy, o);
      ASSERT_TRUE(r.ok);
      EXPECT_LT(r.rms, 2.5e-3);
      EXPECT_GT(r.rms, 3e-4);
      // The fitted wire passes near the noise-free markers.
      const std::vector<Vec3> clean = synthetic_markers(p, a, 0.0, g);
      EXPECT_LT(marker_rms(p, r.a, clean, false), 1.5e-3);
      // Warm start from the truth perturbed by 5 % converges to the same answer.
      o.seed = a * 1.05;
      const FitResult w = fit_shape(p, noisy, o);
      ASSERT_TRUE(w.ok);
      EXPECT_NEAR(w.rms, r.rms, 1e-5);
    }
  }
}

TEST(RodShapeFit, DeterministicUnderSeed) {
  const WireParams p;
  std::mt19937_64 g(5);
  const std::vector<Vec3> m = synthetic_markers(p, wrench(-0.05, 0.3, 0.5, -3.0, 0.7, -0.3), 1e-3, g);
  FitOptions o;
  o.random_seed = 77;
  const FitResult a = fit_shape(p, m, o);
  const FitResult b = fit_shape(p, m, o);
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RodShapeFit, BadInputs) {
  const WireParams p;
  EXPECT_FALSE(fit_shape(p, {}).ok);
  EXPECT_FALSE(fit_shape(p, {Vec3(0, 0, 0)}).ok);
  EXPECT_FALSE(fit_shape(p, {Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0)}).ok);
  WireParams bad = p;
  bad.c(2) = -1.0;
  EXPECT_FALSE(fit_shape(bad, {Vec3(0, 0, 0), Vec3(0.5, 0, 0)}).ok);
}

}  // namespace
}  // namespace ftwire::rod
