/// Feedback that knows its noise: the averager's covariance of the mean against the AR(1) closed
/// form var(mean) = σ²/n·(1 + ρ)/(1 − ρ), the adaptive stop of the averaging, the stop rule and
/// step size with the feedback's covariance (tolerance max(ε, z·σ along the error), the step
/// shrunk by that σ), and the fused feedback (pose + wrench) with its fallback when the two
/// disagree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ftwire/control/bias_tracker.hpp"
#include "ftwire/control/control_law.hpp"
#include "ftwire/control/controller.hpp"
#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/control/wrench_averager.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {
namespace {

const rod::WireParams kWire{};  // Nitinol 2 mm, L = 0.82 m

/// AR(1) samples x_k = ρ x_{k−1} + √(1 − ρ²) σ ε_k (stationary variance σ²) around `mean`.
class Ar1 {
 public:
  Ar1(double rho, const Vec6& sigma, std::uint64_t seed) : rho_(rho), sigma_(sigma), rng_(seed) {
    for (int i = 0; i < 6; ++i) x_(i) = sigma_(i) * n01_(rng_);
  }
  Vec6 next(const Vec6& mean) {
    for (int i = 0; i < 6; ++i) x_(i) = rho_ * x_(i) + std::sqrt(1.0 - rho_ * rho_) * sigma_(i) * n01_(rng_);
    return mean + x_;
  }

 private:
  double rho_;
  Vec6 sigma_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_;
  Vec6 x_ = Vec6::Zero();
};

TEST(WrenchAverager, CovarianceOfTheMeanMatchesTheAr1ClosedForm) {
  for (const double rho : {0.0, 0.6, 0.85}) {
    const Vec6 sigma = (Vec6() << 0.002, 0.002, 0.002, 0.05, 0.05, 0.05).finished();
    constexpr int kN = 60;
    constexpr int kRuns = 1500;
    Ar1 src(rho, sigma, 1234 + static_cast<std::uint64_t>(rho * 100));
    Vec6 spread = Vec6::Zero();    // empirical variance of the mean over runs
    Vec6 reported = Vec6::Zero();  // mean of the reported variances
    for (int r = 0; r < kRuns; ++r) {
      WrenchAverager avg(kN);
      for (int k = 0; k < 50; ++k) src.next(Vec6::Zero());  // decorrelate the runs
      for (int k = 0; k < kN; ++k) avg.add(src.next(Vec6::Zero()));
      ASSERT_TRUE(avg.ready());
      const auto m = avg.mean();
      const auto c = avg.mean_covariance();
      ASSERT_TRUE(m && c);
      spread += m->cwiseAbs2() / kRuns;
      reported += c->diagonal() / kRuns;
    }
    const Vec6 closed = sigma.cwiseAbs2() / kN * (1.0 + rho) / (1.0 - rho);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(spread(i) / closed(i), 1.0, 0.2) << "rho " << rho << " channel " << i;     // the data
      EXPECT_NEAR(reported(i) / closed(i), 1.0, 0.25) << "rho " << rho << " channel " << i;  // the estimate
    }
    if (rho > 0.5) {  // the naive σ²/n would be 4–12× too small
      EXPECT_GT(reported(3), 3.0 * sigma(3) * sigma(3) / kN);
    }
  }
}

TEST(WrenchAverager, AdaptiveRuleAveragesLongerWhenNoisier) {
  AveragingRule rule;
  rule.samples = 5;
  rule.max_samples = 400;
  rule.scale = rod::normalise(kWire, Vec6::Ones());
  rule.target_resolution = 0.1;
  const auto samples_needed = [&](double force_sigma) {
    Ar1 src(0.0, (Vec6() << 1e-5, 1e-5, 1e-5, force_sigma, force_sigma, force_sigma).finished(), 99);
    WrenchAverager avg(rule);
    int n = 0;
    while (!avg.ready() && n < 1000) {
      avg.add(src.next(Vec6::Zero()));
      ++n;
    }
    EXPECT_TRUE(avg.ready());
    return n;
  };
  // Force scale L²/c2 = 12.2 per N: σ_f = 0.001 N is 0.021 normalised per axis, the target is
  // met at the fewest samples; σ_f = 0.05 N (0.61 per axis, √3·0.61/√n ≤ 0.1 ⇒ n ≈ 112);
  // σ_f = 0.5 N never meets it and stops at max_samples.
  EXPECT_EQ(samples_needed(0.001), 5);
  const int mid = samples_needed(0.05);
  EXPECT_GT(mid, 70);
  EXPECT_LT(mid, 170);
  EXPECT_EQ(samples_needed(0.5), 400);
  // The fixed rule ignores the noise.
  WrenchAverager fixed(7);
  for (int k = 0; k < 7; ++k) fixed.add(Vec6::Constant(k));
  EXPECT_TRUE(fixed.ready());
  EXPECT_EQ(fixed.count(), 7);
}

/// A stable wire state and a goal 0.3 (normalised) away from it along the unit direction u.
struct Setup {
  Vec6 a, goal;
};
Setup setup(const Vec6& u_hat) {
  const Vec6 a = rod::denormalise(kWire, (Vec6() << 0.4, 1.2, -0.6, 1.5, -1.0, 0.8).finished());
  const Vec6 goal = rod::denormalise(kWire, rod::normalise(kWire, a) + 0.3 * u_hat.normalized());
  return {a, goal};
}

/// Covariance (N·m, N)² with σ `along` (normalised) on u_hat and `across` on the other directions.
Mat6 covariance(const Vec6& u_hat, double along, double across) {
  const Vec6 u = u_hat.normalized();
  const Mat6 p_along = u * u.transpose();
  const Mat6 cov_hat = along * along * p_along + across * across * (Mat6::Identity() - p_along);
  const Vec6 s_inv = rod::normalise(kWire, Vec6::Ones()).cwiseInverse();
  return s_inv.asDiagonal() * cov_hat * s_inv.asDiagonal();
}

TEST(TaskController, StopsWhenTheErrorIsNotToldFromNoiseAlongIt) {
  const Vec6 u = (Vec6() << 0.0, 0.0, 0.0, 1.0, 0.5, 0.0).finished();
  const auto s = setup(u);
  ControllerConfig cfg;
  cfg.tolerance = 0.05;
  cfg.resolution_z = 2.0;
  TaskSpec task;
  task.goal = s.goal;
  const auto b = rod::forward(kWire, s.a).tip;
  // Loose along the error (σ 0.2: tolerance 0.4 > 0.3): done, and the detail says why.
  {
    TaskController ctl(kWire, cfg);
    ASSERT_FALSE(ctl.start(task, b, s.a));
    const auto d = ctl.update(b, s.a, covariance(u, 0.2, 0.001));
    EXPECT_EQ(d.action, Action::kSucceeded);
    EXPECT_NEAR(d.resolution, 0.2, 1e-9);
    EXPECT_NEAR(d.tolerance, 0.4, 1e-9);
    EXPECT_NE(d.detail.find("resolution"), std::string::npos) << d.detail;
  }
  // Loose only across it: the error is well measured, so the controller moves.
  {
    TaskController ctl(kWire, cfg);
    ASSERT_FALSE(ctl.start(task, b, s.a));
    const auto d = ctl.update(b, s.a, covariance(u, 0.001, 0.5));
    EXPECT_EQ(d.action, Action::kMove);
    EXPECT_NEAR(d.tolerance, 0.05, 1e-9);
    // The step chases the error minus its σ: (1 − 0.001/0.3) of the way, the law's step.
    const Vec6 resolved = s.a + (1.0 - 0.001 / 0.3) * (s.goal - s.a);
    const Step ref = compute_step(kWire, s.a, resolved, cfg.gain, cfg.limits, cfg.loading);
    ASSERT_TRUE(ref.ok);
    EXPECT_LT((d.twist - ref.twist).norm(), 1e-9 * ref.twist.norm());
  }
  // No covariance: the plain ε.
  {
    TaskController ctl(kWire, cfg);
    ASSERT_FALSE(ctl.start(task, b, s.a));
    const auto d = ctl.update(b, s.a);
    EXPECT_EQ(d.action, Action::kMove);
    EXPECT_EQ(d.tolerance, 0.05);
    EXPECT_EQ(d.resolution, 0.0);
  }
  // z = 0 switches the rule off even with a covariance.
  {
    ControllerConfig plain = cfg;
    plain.resolution_z = 0.0;
    TaskController ctl(kWire, plain);
    ASSERT_FALSE(ctl.start(task, b, s.a));
    EXPECT_EQ(ctl.update(b, s.a, covariance(u, 0.2, 0.2)).action, Action::kMove);
  }
}

TEST(TaskController, LooksLongerBeforeCallingAnUnresolvedErrorReached) {
  const Vec6 u = (Vec6() << 0.0, 0.0, 0.0, 1.0, 0.5, 0.0).finished();
  const auto s = setup(u);
  ControllerConfig cfg;
  cfg.tolerance = 0.05;
  cfg.samples = 10;
  cfg.refine_samples = 60;
  TaskSpec task;
  task.goal = s.goal;
  const auto b = rod::forward(kWire, s.a).tip;
  TaskController ctl(kWire, cfg);
  ASSERT_FALSE(ctl.start(task, b, s.a));
  // 0.3 < z·σ = 0.4 with 10 samples, but 0.3 > ε: hold and average 60.
  const auto d1 = ctl.update(b, s.a, covariance(u, 0.2, 0.001));
  EXPECT_EQ(d1.action, Action::kMeasure);
  EXPECT_EQ(d1.samples, 60);
  EXPECT_FALSE(d1.terminal());
  // The longer average resolves it (σ 0.08: tolerance 0.16 < 0.3): a step, and near the goal the
  // next feedback is again the long one.
  const auto d2 = ctl.update(b, s.a, covariance(u, 0.08, 0.001));
  EXPECT_EQ(d2.action, Action::kMove);
  EXPECT_EQ(d2.samples, 60);
  // Still unresolved after a long average: reached, with the precision in the detail.
  const auto d3 = ctl.update(b, s.a, covariance(u, 0.2, 0.001));
  EXPECT_EQ(d3.action, Action::kSucceeded);
  EXPECT_NE(d3.detail.find("resolution 0.2"), std::string::npos) << d3.detail;
  // Far from the goal the short average is asked for.
  TaskController far(kWire, cfg);
  TaskSpec distant;
  distant.goal = rod::denormalise(kWire, rod::normalise(kWire, s.a) + 2.0 * u.normalized());
  ASSERT_FALSE(far.start(distant, b, s.a));
  const auto d4 = far.update(b, s.a, covariance(u, 0.01, 0.01));
  EXPECT_EQ(d4.action, Action::kMove);
  EXPECT_EQ(d4.samples, 10);
}

TEST(FusedFeedback, UsesThePoseWhenConsistentAndTheWrenchAsMeasuredWhenNot) {
  const Vec6 a = rod::denormalise(kWire, (Vec6() << 0.4, 1.2, -0.6, 1.5, -1.0, 0.8).finished());
  const auto b = rod::forward(kWire, a).tip;
  FusionConfig cfg;
  cfg.pose_std_m = 0.001;
  cfg.pose_std_rad = 0.005;
  const Vec6 sd = cfg.sample_std / std::sqrt(10.0);
  const Mat6 cov = Vec6(sd.cwiseAbs2()).asDiagonal();
  // Noise of one σ on the force: the pose pulls the estimate back towards the truth.
  Vec6 measured = a;
  measured.tail<3>() += sd.tail<3>();
  const auto f = fused_feedback(kWire, Loading{}, cfg, measured, cov, 10, b);
  ASSERT_TRUE(f.ok) << f.error;
  EXPECT_TRUE(f.fused);
  EXPECT_TRUE(f.consistent);
  EXPECT_LT(rod::distance(kWire, f.a, a), 0.3 * rod::distance(kWire, measured, a));
  EXPECT_LT(f.resolution, 0.5 * std::sqrt((rod::normalise(kWire, Vec6::Ones()).asDiagonal() * cov *
                                           rod::normalise(kWire, Vec6::Ones()).asDiagonal())
                                              .trace()));
  // A contact of 40 σ: the two disagree, the feedback is the wrench as measured.
  Vec6 pushed = a;
  pushed(4) += 40.0 * sd(4);
  const auto g = fused_feedback(kWire, Loading{}, cfg, pushed, cov, 10, b);
  ASSERT_TRUE(g.ok);
  EXPECT_FALSE(g.consistent);
  EXPECT_FALSE(g.fused);
  EXPECT_EQ(g.a, pushed);
  // Disabled: the wrench with its own covariance; with < 3 samples the configured noise stands in.
  FusionConfig off = cfg;
  off.enabled = false;
  const auto h = fused_feedback(kWire, Loading{}, off, measured, std::nullopt, 4, b);
  ASSERT_TRUE(h.ok);
  EXPECT_FALSE(h.fused);
  EXPECT_EQ(h.a, measured);
  EXPECT_NEAR(h.covariance(3, 3), cfg.sample_std(3) * cfg.sample_std(3) / 4.0, 1e-15);
  // Bad input: a one-line failure and the wrench as it came.
  Vec6 nan = a;
  nan(0) = NAN;
  const auto k = fused_feedback(kWire, Loading{}, cfg, nan, cov, 10, b);
  EXPECT_FALSE(k.ok);
  EXPECT_EQ(k.error.find('\n'), std::string::npos);
  FusionConfig bad = cfg;
  bad.pose_std_m = -1.0;
  EXPECT_TRUE(bad.validate().has_value());
}

TEST(BiasTracker, IsTheScalarKalmanFilterWhenThePosePinsTheWireState) {
  const Vec6 p0 = Vec6::Constant(0.03);  // σ of β at the start
  BiasTracker t(p0, Vec6::Constant(0.01));
  const double p = 0.03 * 0.03;
  const double r = 0.02 * 0.02;  // variance of ã
  const Vec6 measured = Vec6::Constant(0.05);
  const Vec6 fused = Vec6::Constant(0.01);  // â, known exactly (Σ_â = 0)
  ASSERT_TRUE(t.update(measured, r * Mat6::Identity(), fused, Mat6::Zero()));
  const double g = p / (p + r);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(t.bias()(i), g * 0.04, 1e-12);
    EXPECT_NEAR(t.covariance()(i, i), p * r / (p + r), 1e-15);
  }
  // The random walk: P grows by drift²·Δt (0.5 s).
  const double before = t.covariance()(0, 0);
  t.predict(1'000'000'000);
  t.predict(1'500'000'000);
  EXPECT_NEAR(t.covariance()(0, 0), before + 0.01 * 0.01 * 0.5, 1e-15);
  // A bias known exactly does not move.
  BiasTracker known(Vec6::Zero(), Vec6::Zero());
  ASSERT_TRUE(known.update(measured, r * Mat6::Identity(), fused, Mat6::Zero()));
  EXPECT_EQ(known.bias(), Vec6::Zero());
  EXPECT_FALSE(known.update(Vec6::Constant(NAN), Mat6::Identity(), fused, Mat6::Zero()));
}

/// A constant sensor bias of 0.04 N / 0.001 N·m per axis under the feedback of 30 configurations
/// (exact poses, 60-sample wrench noise): the tracker learns it, and the fused states are far
/// closer to the truth than without it.
TEST(BiasTracker, LearnsAConstantBiasOverVaryingConfigurations) {
  const Vec6 beta = (Vec6() << 0.001, -0.001, 0.001, 0.04, -0.04, 0.03).finished();
  FusionConfig cfg;
  cfg.pose_std_m = 0.001;
  cfg.pose_std_rad = 0.005;
  const Vec6 sd = cfg.sample_std / std::sqrt(60.0);
  const Mat6 cov = Vec6(sd.cwiseAbs2()).asDiagonal();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  BiasTracker tracker((Vec6() << 0.002, 0.002, 0.002, 0.05, 0.05, 0.05).finished(),
                      Vec6::Zero());  // drifted for a while
  double err_tracked_late = 0.0;
  double err_plain_late = 0.0;
  int late = 0;
  int used = 0;
  for (int k = 0; k < 200 && used < 30; ++k) {
    Vec6 h;
    h << 0.6 * u(rng), 1.5 * u(rng), 0.6 * u(rng), 2.0 * u(rng), 2.0 * u(rng), 2.0 * u(rng);
    const Vec6 a = rod::denormalise(kWire, h);
    const auto f = rod::forward(kWire, a);
    if (!f.ok || !f.stable || f.singular) continue;
    ++used;
    Vec6 measured = a + beta;
    for (int i = 0; i < 6; ++i) measured(i) += sd(i) * n01(rng);
    const auto tracked =
        fused_feedback(kWire, Loading{}, cfg, measured, cov, 60, f.tip, std::nullopt, &tracker, true);
    const auto plain = fused_feedback(kWire, Loading{}, cfg, measured, cov, 60, f.tip);
    ASSERT_TRUE(tracked.ok && plain.ok) << tracked.error << plain.error;
    if (used > 20) {
      err_tracked_late += rod::distance(kWire, tracked.a, a);
      err_plain_late += rod::distance(kWire, plain.a, a);
      ++late;
    }
  }
  ASSERT_EQ(used, 30);
  ASSERT_GT(late, 0);
  // The force bias is learnt to within a third of itself (the torque one is below the noise).
  EXPECT_LT((tracker.bias() - beta).tail<3>().norm(), 0.35 * beta.tail<3>().norm())
      << tracker.bias().transpose() << " vs " << beta.transpose();
  EXPECT_LT(err_tracked_late, 0.6 * err_plain_late);
}

}  // namespace
}  // namespace ftwire::control
