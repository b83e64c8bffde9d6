/// End-to-end tests of the estimator on synthetic, gravity-free data (CVODE-generated tips,
/// RK4 model): recovery, determinism, round-wire option, degenerate data, converged flag.
#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/estimator.hpp"
#include "synthetic.hpp"

namespace ftwire::identification {
namespace {

namespace syn = testing;

EstimatorConfig config(CostKind kind, std::uint64_t seed = 1) {
  EstimatorConfig c;
  c.cost.kind = kind;
  c.seed = seed;
  return c;
}

void expect_within(const Estimate& e, const rod::WireParams& truth, double rel) {
  ASSERT_TRUE(e.ok()) << e.message;
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.c[k], truth.c[k], rel * truth.c[k]) << "c" << k + 1;
  EXPECT_NEAR(e.L, truth.L, rel * truth.L) << "L";
}

/// Gravity-free, noise-free: ≤ 1 % on every parameter from 5 samples (issue 6 target).
/// `step` is the random-walk step in the normalised wrench (synthetic.hpp).
void check_noise_free(CostKind kind, double step) {
  for (const auto& preset : {syn::nitinol_presets()[1], syn::nitinol_presets()[2]}) {
    SCOPED_TRACE(preset.name);
    const rod::WireParams truth = syn::params_of(preset);
    const auto t = syn::make_trajectory(truth, 5, 21, syn::Noise{}, step);
    const Estimate e = identify(t.clean, config(kind));
    expect_within(e, truth, 0.01);
    EXPECT_TRUE(e.converged);
    EXPECT_EQ(e.samples, 5);
    EXPECT_LT(e.sigma_L, 0.01 * truth.L);
  }
}

TEST(NoiseFree, AbsoluteRecoversEveryParameterWithin1PercentFrom5Samples) {
  check_noise_free(CostKind::kAbsolute, 0.6);
}

TEST(NoiseFree, DifferentialRecoversEveryParameterWithin1PercentFrom5Samples) {
  // Small steps: the differential cost's finite-step model error is O(δa³) (midpoint rule).
  check_noise_free(CostKind::kDifferential, 0.15);
}

TEST(Estimator, NoisyDataWithinToleranceAndSigmaIsHonest) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto t = syn::make_trajectory(truth, 10, 33, syn::default_noise());
  const Estimate e = identify(t.noisy, config(CostKind::kAbsolute));
  expect_within(e, truth, 0.03);
  // The reported σ must cover the actual error at ≈ 4σ for every parameter.
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(std::abs(e.c[k] - truth.c[k]), 4.0 * e.sigma_c[k] + 1e-4 * truth.c[k]);
  EXPECT_LT(std::abs(e.L - truth.L), 4.0 * e.sigma_L + 1e-4 * truth.L);
  EXPECT_GT(e.sigma_c[0], 0.0);
}

/// Two updates on `samples` (the converged rule needs two agreeing ones).
Estimate twice(const std::vector<Sample>& samples, const EstimatorConfig& c) {
  Estimator est(c);
  for (const Sample& s : samples) EXPECT_FALSE(est.add_sample(s).has_value());
  (void)est.update();
  return est.update();
}

TEST(Estimator, HuberAbsorbsOneBadSampleAndManyAreNeverConverged) {
  // Noise weighting set to the data's noise: good samples have whitened norms below the Huber
  // δ = 5. One sample 40σ off in force (a wrench averaged over a motion) is down-weighted and
  // the estimate stays accurate and converged; when half the samples are off, rule 6 (at most
  // 20 % outliers) withholds `converged`.
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const syn::Noise noise = syn::default_noise();
  const auto t = syn::make_trajectory(truth, 10, 33, noise);
  EstimatorConfig c = config(CostKind::kAbsolute);
  c.cost.noise.enabled = true;
  c.cost.noise.torque_Nm = noise.torque_Nm;
  c.cost.noise.force_N = noise.force_N;
  c.cost.noise.rotation_rad = noise.rotation_rad;
  c.cost.noise.translation_m = noise.translation_m;
  const Estimate g = twice(t.noisy, c);
  expect_within(g, truth, 0.03);
  EXPECT_EQ(g.outliers, 0);
  EXPECT_TRUE(g.converged);

  std::vector<Sample> one = t.noisy;
  one[4].a.tail<3>() += Vec3(40.0 * noise.force_N, 0.0, 0.0);
  const Estimate h = twice(one, c);
  expect_within(h, truth, 0.03);
  EXPECT_EQ(h.outliers, 1);
  EXPECT_TRUE(h.converged);

  std::vector<Sample> half = t.noisy;
  for (std::size_t i = 0; i < half.size(); i += 2)
    half[i].a.tail<3>() += 10.0 * noise.force_N * Vec3(std::cos(1.3 * i), std::sin(1.3 * i), 0.5);
  const Estimate w = twice(half, c);
  ASSERT_TRUE(w.ok()) << w.message;
  EXPECT_GE(w.outliers, 3);
  EXPECT_FALSE(w.converged);
  // Rules 1–5 alone would call it converged: rule 6 is what withholds it.
  EstimatorConfig lax = c;
  lax.convergence.max_outlier_fraction = 1.0;
  EXPECT_TRUE(twice(half, lax).converged);
}

TEST(Estimator, RoundWireOptionTiesC2AndC3) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[3]);
  const auto t = syn::make_trajectory(truth, 4, 8, syn::Noise{});
  EstimatorConfig c = config(CostKind::kAbsolute);
  c.round = true;
  const Estimate e = identify(t.clean, c);
  expect_within(e, truth, 0.01);
  EXPECT_EQ(e.c[1], e.c[2]);
  EXPECT_EQ(e.sigma_c[1], e.sigma_c[2]);
}

TEST(Estimator, SameSeedIdenticalDifferentSeedStillConverges) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[0]);
  const auto t = syn::make_trajectory(truth, 5, 4, syn::default_noise().scaled(0.5));
  const Estimate a = identify(t.noisy, config(CostKind::kAbsolute, 17));
  const Estimate b = identify(t.noisy, config(CostKind::kAbsolute, 17));
  ASSERT_TRUE(a.ok()) << a.message;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.c[k], b.c[k]);
    EXPECT_EQ(a.sigma_c[k], b.sigma_c[k]);
  }
  EXPECT_EQ(a.L, b.L);
  EXPECT_EQ(a.update, b.update);
  const Estimate c = identify(t.noisy, config(CostKind::kAbsolute, 99));
  ASSERT_TRUE(c.ok()) << c.message;
  // A different seed explores differently but must land on the same optimum.
  EXPECT_NEAR(c.L, a.L, 1e-4 * a.L);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.c[k], a.c[k], 1e-4 * a.c[k]);
  expect_within(c, truth, 0.03);
}

TEST(Estimator, IncrementalUpdatesConvergeAndFirstUpdateIsNeverConverged) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[2]);
  const auto t = syn::make_trajectory(truth, 6, 12, syn::Noise{});
  Estimator est(config(CostKind::kAbsolute, 5));
  EXPECT_EQ(est.estimate().status, Status::kNoUpdate);
  std::vector<Status> statuses;
  for (const Sample& s : t.clean) {
    ASSERT_FALSE(est.add_sample(s).has_value());
    const Estimate& e = est.update();
    statuses.push_back(e.status);
    if (e.update == 3) {
      EXPECT_FALSE(e.converged);  // first kOk update: no previous estimate to agree with
    }
  }
  EXPECT_EQ(statuses[0], Status::kTooFewSamples);
  EXPECT_EQ(statuses[1], Status::kTooFewSamples);
  EXPECT_EQ(statuses[2], Status::kOk);
  expect_within(est.estimate(), truth, 0.01);
  EXPECT_TRUE(est.estimate().converged);
  est.reset();
  EXPECT_TRUE(est.samples().empty());
  EXPECT_EQ(est.estimate().status, Status::kNoUpdate);
}

TEST(Degenerate, AllSamplesAtOnePose) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto t = syn::make_trajectory(truth, 1, 2, syn::Noise{});
  std::vector<Sample> same(6, t.clean[0]);
  for (std::size_t i = 0; i < same.size(); ++i) same[i].t = 0.1 * static_cast<double>(i);
  const Estimate e = identify(same, config(CostKind::kAbsolute));
  EXPECT_EQ(e.status, Status::kSinglePose) << e.message;
  EXPECT_FALSE(e.converged);
  EXPECT_FALSE(e.message.empty());
}

TEST(Degenerate, NaNIsRejected) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  auto t = syn::make_trajectory(truth, 5, 2, syn::Noise{});
  t.clean[3].b.translation().x() = std::nan("");
  const Estimate e = identify(t.clean, config(CostKind::kAbsolute));
  EXPECT_EQ(e.status, Status::kInvalidSample);
  EXPECT_NE(e.message.find("sample 3"), std::string::npos) << e.message;
  Estimator est(config(CostKind::kAbsolute));
  EXPECT_TRUE(est.add_sample(t.clean[3]).has_value());
  EXPECT_TRUE(est.samples().empty());
  Sample torque_nan = t.clean[0];
  torque_nan.a[0] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(est.add_sample(torque_nan).has_value());
}

TEST(Degenerate, TooFewSamples) {
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto t = syn::make_trajectory(truth, 2, 2, syn::Noise{});
  EXPECT_EQ(identify(t.clean, config(CostKind::kAbsolute)).status, Status::kTooFewSamples);
  EXPECT_EQ(identify({}, config(CostKind::kDifferential)).status, Status::kTooFewSamples);
}

TEST(Degenerate, PureTwistOfAStraightWireLeavesBendingUnobservable) {
  // Straight wire under pure torsion: b = (rotation τ1·L/c1 about x, translation L·e1) depends on
  // c1 and L only, so c2, c3 are not determined: the estimator must say so.
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  std::vector<Sample> s;
  for (int i = 0; i < 5; ++i) {
    Sample x;
    x.t = 0.1 * i;
    x.a[0] = 0.01 * (i + 1);
    const double phi = x.a[0] * truth.L / truth.c[0];
    x.b = geometry::make_pose(geometry::exp_so3(Vec3(phi, 0, 0)), Vec3(truth.L, 0, 0));
    s.push_back(x);
  }
  const Estimate e = identify(s, config(CostKind::kAbsolute));
  EXPECT_EQ(e.status, Status::kUnobservable) << e.message;
}

TEST(Estimator, RejectsInvalidConfig) {
  EstimatorConfig c;
  c.pso.particles = 1;
  EXPECT_THROW(Estimator{c}, std::invalid_argument);
  c = EstimatorConfig{};
  c.bounds.c_min[1] = -1.0;
  EXPECT_THROW(Estimator{c}, std::invalid_argument);
}

TEST(Estimator, SlidingWindowKeepsTheNewestSamples) {
  EstimatorConfig c;
  c.max_samples = 4;
  Estimator est(c);
  for (int i = 0; i < 7; ++i) {
    Sample s;
    s.t = i;
    est.add_sample(s);
  }
  ASSERT_EQ(est.samples().size(), 4u);
  EXPECT_EQ(est.samples().front().t, 3.0);
  EXPECT_EQ(est.samples().back().t, 6.0);
}

}  // namespace
}  // namespace ftwire::identification
