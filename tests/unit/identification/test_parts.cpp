/// Unit tests of the building blocks: generator, parameterisation, PSO, LM, uncertainty, costs.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/absolute_cost.hpp"
#include "ftwire/identification/bounds.hpp"
#include "ftwire/identification/data_check.hpp"
#include "ftwire/identification/differential_cost.hpp"
#include "ftwire/identification/levenberg_marquardt.hpp"
#include "ftwire/identification/pso.hpp"
#include "ftwire/identification/rng.hpp"
#include "ftwire/identification/uncertainty.hpp"
#include "synthetic.hpp"

namespace ftwire::identification {
namespace {

namespace syn = testing;

TEST(Rng, DeterministicAndUniform) {
  Rng a(42), b(42), c(43);
  double sum = 0.0;
  double lo = 1.0, hi = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.uniform();
    ASSERT_EQ(x, b.uniform());
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_NE(a.next(), c.next());
  EXPECT_NEAR(sum / 20000, 0.5, 0.01);  // 4.5 σ of the mean of U(0,1) is 0.009
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  Rng s(5);
  const auto st = s.state();
  const double x = s.uniform();
  s.set_state(st);
  EXPECT_EQ(x, s.uniform());
}

TEST(Parameterisation, RoundTripAndRoundWire) {
  Bounds b;
  const Parameterisation general(b, false), round(b, true);
  EXPECT_EQ(general.dimension(), 4);
  EXPECT_EQ(round.dimension(), 3);
  const Eigen::Vector4d eta(0.042, 0.05, 0.06, 0.82);
  EXPECT_LT((general.eta(general.theta(eta)) - eta).norm(), 1e-14);
  const Eigen::Vector4d r = round.eta(round.theta(eta));
  EXPECT_DOUBLE_EQ(r[1], r[2]);
  EXPECT_NEAR(r[1], std::sqrt(0.05 * 0.06), 1e-14);
  const Eigen::VectorXd u = Eigen::VectorXd::Constant(4, 0.3);
  EXPECT_LT((general.to_unit(general.from_unit(u)) - u).norm(), 1e-14);
  // ∂η/∂θ against finite differences.
  const Eigen::VectorXd th = round.theta(eta);
  const Eigen::MatrixXd D = round.eta_jacobian(th);
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd t2 = th;
    t2[k] += 1e-7;
    EXPECT_LT(((round.eta(t2) - round.eta(th)) / 1e-7 - D.col(k)).norm(), 1e-6);
  }
  Bounds bad = b;
  bad.L_min = 2.0;
  EXPECT_TRUE(bad.validate().has_value());
}

TEST(Pso, FindsMinimumOfShiftedSphereAndReseeds) {
  PsoOptions opt;
  opt.particles = 20;
  opt.stagnation_limit = 5;
  Rng rng(3);
  Swarm sw(4, opt, rng);
  const Eigen::Vector4d target(0.2, 0.7, 0.45, 0.9);
  const UnitObjective f = [&](const Eigen::VectorXd& u) { return (u - target).squaredNorm(); };
  sw.refresh(f);
  int reseeded = 0;
  for (int i = 0; i < 150; ++i) reseeded += sw.step(f, rng);
  EXPECT_LT((sw.best_x() - target).norm(), 1e-3);
  EXPECT_GT(reseeded, 0);  // a converged swarm stagnates, so the guard must have fired
  for (const Particle& p : sw.particles()) {
    EXPECT_TRUE((p.x.array() >= 0.0).all() && (p.x.array() <= 1.0).all());
  }
  // offer(): a better external point becomes the global best.
  sw.offer(target, 0.0);
  EXPECT_EQ(sw.best_cost(), 0.0);
}

TEST(Pso, LatinHypercubeCoversEveryStratum) {
  PsoOptions opt;
  opt.particles = 10;
  Rng rng(9);
  Swarm sw(3, opt, rng);
  for (int k = 0; k < 3; ++k) {
    std::set<int> strata;
    for (const Particle& p : sw.particles()) strata.insert(static_cast<int>(p.x[k] * 10));
    EXPECT_EQ(strata.size(), 10u);
  }
}

TEST(LevenbergMarquardt, SolvesRosenbrockAndRespectsBounds) {
  const ResidualFunction rosen = [](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    r.resize(2);
    r << 10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0];
    return true;
  };
  LmOptions opt;
  opt.max_iterations = 200;
  const Eigen::Vector2d lo(-5, -5), hi(5, 5);
  const LmResult res = levenberg_marquardt(rosen, Eigen::Vector2d(-1.2, 1.0), lo, hi, opt);
  EXPECT_TRUE(res.converged) << res.reason;
  EXPECT_NEAR(res.theta[0], 1.0, 1e-5);
  EXPECT_NEAR(res.theta[1], 1.0, 1e-5);
  // Optimum outside the box: the solution sits on the bound.
  const Eigen::Vector2d hi2(0.5, 5);
  const LmResult b = levenberg_marquardt(rosen, Eigen::Vector2d(0.0, 0.0), lo, hi2, opt);
  EXPECT_LE(b.theta[0], 0.5);
  EXPECT_NEAR(b.theta[0], 0.5, 1e-6);
}

TEST(Uncertainty, MatchesLinearLeastSquaresFormula) {
  // r(θ) = Xθ − y: σ² (XᵀX)⁻¹ with σ² = ‖r‖²/(m−d) exactly; θ = log η so σ_η = η σ_θ.
  Rng rng(1);
  const int m = 40;
  Eigen::MatrixXd X(m, 4);
  Eigen::VectorXd y(m);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < 4; ++k) X(i, k) = rng.normal();
    y[i] = rng.normal();
  }
  const Eigen::VectorXd th = (X.transpose() * X).ldlt().solve(X.transpose() * y);
  const Eigen::VectorXd r = X * th - y;
  const Parameterisation param(Bounds{}, false);
  const Uncertainty u = gauss_newton_uncertainty(X, r, param, th);
  ASSERT_TRUE(u.ok);
  const double s2 = r.squaredNorm() / (m - 4);
  const Eigen::MatrixXd cov = s2 * (X.transpose() * X).inverse();
  const Eigen::Vector4d eta = param.eta(th);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(u.sigma[k], eta[k] * std::sqrt(cov(k, k)), 1e-12 * eta[k]);
  EXPECT_EQ(u.dof, m - 4);
  // A duplicated column is rank-deficient: infinite condition.
  Eigen::MatrixXd Xd = X;
  Xd.col(3) = Xd.col(2);
  EXPECT_GT(gauss_newton_uncertainty(Xd, r, param, th).condition, 1e10);
}

class CostAtTruth : public ::testing::Test {
 protected:
  rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  CostOptions opt;
  void SetUp() override {
    opt.length_scale_m = 0.55;
    opt.integrator_steps = 400;
  }
};

TEST_F(CostAtTruth, AbsoluteResidualsVanishAtTruthOnly) {
  const auto t = syn::make_trajectory(truth, 6, 5, syn::Noise{});
  Eigen::VectorXd r;
  ASSERT_TRUE(absolute_residuals(truth, t.clean, opt, r));
  ASSERT_EQ(r.size(), 36);
  EXPECT_LT(r.lpNorm<Eigen::Infinity>(), 1e-6);  // RK4 vs CVODE only
  rod::WireParams off = truth;
  off.c[0] *= 1.05;
  ASSERT_TRUE(absolute_residuals(off, t.clean, opt, r));
  EXPECT_GT(r.lpNorm<Eigen::Infinity>(), 1e-3);
}

TEST_F(CostAtTruth, DifferentialMidpointRuleIsThirdOrderStartIsSecond) {
  // Model error of one finite step against its size: halving δa divides the residual by ≈8
  // (midpoint rule) or ≈4 (J at the start point, as in the thesis).
  const Vec6 a0 = rod::denormalise(truth, (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished());
  const Vec6 dir = rod::denormalise(truth, (Vec6() << 0.3, -0.2, 0.4, 0.1, -0.3, 0.2).finished());
  rod::ForwardOptions ref;
  ref.integrator = rod::Integrator::kCvode;
  ref.rtol = 1e-12;
  ref.atol = 1e-14;
  ref.points = 2;
  ref.jacobian = false;
  ref.stability = false;
  ref.self_intersection = false;
  double prev_mid = 0.0, prev_start = 0.0;
  for (double h : {0.4, 0.2, 0.1}) {
    std::vector<Sample> s(2);
    s[0].a = a0;
    s[1].a = a0 + h * dir;
    for (Sample& x : s) {
      const auto f = rod::forward(truth, x.a, ref);
      ASSERT_TRUE(f.ok) << f.error;
      x.b = f.tip;
    }
    Eigen::VectorXd r;
    opt.jacobian_point = JacobianPoint::kMidpoint;
    ASSERT_TRUE(differential_residuals(truth, s, opt, r));
    const double mid = r.norm();
    opt.jacobian_point = JacobianPoint::kStart;
    ASSERT_TRUE(differential_residuals(truth, s, opt, r));
    const double start = r.norm();
    EXPECT_LT(mid, start);
    if (prev_mid > 0.0) {
      EXPECT_GT(prev_mid / mid, 6.0) << "h = " << h;
      EXPECT_LT(prev_mid / mid, 10.0) << "h = " << h;
      EXPECT_GT(prev_start / start, 3.3) << "h = " << h;
      EXPECT_LT(prev_start / start, 5.0) << "h = " << h;
    }
    prev_mid = mid;
    prev_start = start;
  }
}

TEST(DataCheck, CountsDistinctPosesAndRejectsBadSamples) {
  std::vector<Sample> s(4);
  for (int i = 0; i < 4; ++i) s[static_cast<std::size_t>(i)].b.translation() = Vec3(0.5, 0.0, 0.0);
  DataCheckOptions opt;
  DataCheck dc = check_samples(s, opt, 0.5);
  EXPECT_EQ(dc.status, Status::kSinglePose);
  EXPECT_EQ(dc.distinct_poses, 1);
  s[1].b.translation().y() = 0.01;
  s[2].b.translation().z() = 0.01;
  dc = check_samples(s, opt, 0.5);
  EXPECT_EQ(dc.status, Status::kOk) << dc.message;
  EXPECT_EQ(dc.distinct_poses, 3);
  s[3].a[2] = std::nan("");
  dc = check_samples(s, opt, 0.5);
  EXPECT_EQ(dc.status, Status::kInvalidSample);
  EXPECT_NE(dc.message.find("sample 3"), std::string::npos);
  dc = check_samples(std::span<const Sample>(s.data(), 2), opt, 0.5);
  EXPECT_EQ(dc.status, Status::kTooFewSamples);
}

}  // namespace
}  // namespace ftwire::identification
