/// Pose–wrench fusion (estimation/pose_wrench_fusion.hpp) on the soft Nitinol 2 mm × 820 mm wire:
/// the two limits (a pose known to nothing gives the measured wrench back; a pose known exactly
/// gives rod::shoot's equilibrium at b), the posterior covariance and χ² against Monte Carlo with
/// the model's own noise (both linear-Gaussian closed forms: E[χ²] = 6 degrees of freedom, the
/// spread of â − a* equals the reported covariance), a contact that the pose cannot explain
/// flagged as inconsistent, and bad input refused with one line.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ftwire/estimation/pose_wrench_fusion.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::estimation {
namespace {

rod::WireParams soft_wire() {
  rod::WireParams p;
  p.c = geometry::Vec3(0.042, 0.055, 0.055);  // N·m², Nitinol 2 mm
  p.L = 0.82;                                 // m
  return p;
}

/// A stable, clearly bent equilibrium (normalised â = (0.4, 1.2, −0.6, 1.5, −1.0, 0.8)).
Vec6 true_wrench(const rod::WireParams& p) {
  return rod::denormalise(p, (Vec6() << 0.4, 1.2, -0.6, 1.5, -1.0, 0.8).finished());
}

/// Σ of a 10-sample mean of the simulated sensor (σ = 0.002 N·m, 0.05 N per sample), (N·m, N)².
Mat6 wrench_cov() {
  Vec6 sd;
  sd << Eigen::Vector3d::Constant(0.002), Eigen::Vector3d::Constant(0.05);
  return Mat6((sd / std::sqrt(10.0)).array().square().matrix().asDiagonal());
}

rod::ForwardOptions options(const geometry::Vec3& load) {
  rod::ForwardOptions o;
  o.load = load;
  return o;
}

class Fusion : public ::testing::TestWithParam<bool> {
 protected:
  /// Weight ρA·g of the wire (kg/m 0.0247) with g along −z of the base frame, or none.
  [[nodiscard]] geometry::Vec3 load() const {
    return GetParam() ? rod::weight(0.0247, geometry::Vec3(0.0, 0.0, -rod::kStandardGravity))
                      : geometry::Vec3::Zero();
  }
};

TEST_P(Fusion, PoseKnownToNothingGivesTheMeasuredWrench) {
  const auto p = soft_wire();
  const Vec6 a = true_wrench(p);
  const auto f = rod::forward(p, a, options(load()));
  ASSERT_TRUE(f.ok && f.stable) << f.error;
  FusionInput in;
  in.wrench = a + rod::denormalise(p, Vec6::Constant(0.2));  // off the pose by 0.2 per axis
  in.wrench_cov = wrench_cov();
  in.pose = f.tip;
  in.pose_cov = pose_covariance(1e4, 1e4);
  FusionOptions o;
  o.forward = options(load());
  const auto r = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_LT(rod::distance(p, r.a, in.wrench), 1e-6);
  // The covariance is the prior's then.
  EXPECT_LT((r.covariance - in.wrench_cov).norm(), 1e-6 * in.wrench_cov.norm());
}

TEST_P(Fusion, ExactPoseGivesTheEquilibriumAtThatPose) {
  const auto p = soft_wire();
  const Vec6 a = true_wrench(p);
  const auto f = rod::forward(p, a, options(load()));
  ASSERT_TRUE(f.ok && f.stable) << f.error;
  FusionInput in;
  in.wrench = a + rod::denormalise(p, (Vec6() << 0.3, -0.2, 0.1, -0.4, 0.3, 0.2).finished());
  in.wrench_cov = wrench_cov();
  in.pose = f.tip;
  in.pose_cov = pose_covariance(1e-7, 1e-7);
  FusionOptions o;
  o.forward = options(load());
  const auto r = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(r.ok) << r.error;
  rod::ShootOptions so;
  so.forward = options(load());
  const auto s = rod::shoot(p, in.pose, in.wrench, so);
  ASSERT_TRUE(s.converged) << s.error;
  EXPECT_LT(rod::distance(p, s.a, a), 1e-6);  // the branch of the measurement
  EXPECT_LT(rod::distance(p, r.a, s.a), 1e-4);
  EXPECT_LT(r.pose_residual.norm(), 1e-6);
  // Far more precise than the wrench alone: the pose fixes a (J invertible off the singular set).
  const Vec6 s_n = rod::normalise(p, Vec6::Ones());
  const double prior_trace = (s_n.asDiagonal() * wrench_cov() * s_n.asDiagonal()).trace();
  EXPECT_LT(r.resolution * r.resolution, 1e-3 * prior_trace);
}

/// Monte Carlo with the model's own noise: draws ã ~ N(a*, Σ_a) and b = Γ(a*)·exp(ξ), ξ ~ N(0, Σ_b).
TEST_P(Fusion, CovarianceAndChiSquareMatchMonteCarlo) {
  const auto p = soft_wire();
  const Vec6 a = true_wrench(p);
  const auto f = rod::forward(p, a, options(load()));
  ASSERT_TRUE(f.ok && f.stable) << f.error;
  const Mat6 sa = wrench_cov();
  const Mat6 sb = pose_covariance(0.005, 0.002);  // 0.3°, 2 mm: the pose and the wrench both count
  const Mat6 la = sa.llt().matrixL();
  const Mat6 lb = sb.llt().matrixL();
  std::mt19937_64 rng(GetParam() ? 11 : 12);
  std::normal_distribution<double> n01;
  const auto draw = [&] {
    Vec6 z;
    for (int i = 0; i < 6; ++i) z(i) = n01(rng);
    return z;
  };
  FusionOptions o;
  o.forward = options(load());
  constexpr int kDraws = 300;
  const Vec6 s_n = rod::normalise(p, Vec6::Ones());
  Mat6 spread = Mat6::Zero();  // Σ (â − a*)(â − a*)ᵀ, normalised
  Mat6 reported = Mat6::Zero();
  double chi2 = 0.0;
  for (int k = 0; k < kDraws; ++k) {
    FusionInput in;
    in.wrench = a + la * draw();
    in.wrench_cov = sa;
    in.pose = f.tip * geometry::exp_se3(lb * draw());
    in.pose_cov = sb;
    const auto r = fuse_pose_wrench(p, in, o);
    ASSERT_TRUE(r.ok) << r.error;
    const Vec6 e = s_n.cwiseProduct(r.a - a);
    spread += e * e.transpose() / kDraws;
    reported += s_n.asDiagonal() * r.covariance * s_n.asDiagonal() / kDraws;
    chi2 += r.chi2 / kDraws;
  }
  // Trace within 20 % (300 draws: the standard error of a trace is ≈ 8 %).
  EXPECT_NEAR(spread.trace() / reported.trace(), 1.0, 0.2);
  // E[χ²] = 12 residuals − 6 parameters = 6; the standard error of the mean of 300 is 0.2.
  EXPECT_NEAR(chi2, 6.0, 1.0);
  // Fusion never loses information: the posterior is tighter than the wrench alone.
  const Mat6 prior = s_n.asDiagonal() * sa * s_n.asDiagonal();
  EXPECT_LT(reported.trace(), 0.5 * prior.trace());
}

TEST_P(Fusion, ContactThePoseCannotExplainIsInconsistent) {
  const auto p = soft_wire();
  const Vec6 a = true_wrench(p);
  const auto f = rod::forward(p, a, options(load()));
  ASSERT_TRUE(f.ok);
  FusionInput in;
  in.wrench = a;
  in.wrench(4) += 0.5;  // N: an obstacle pushing; 0.5 N is 32 σ of the mean
  in.wrench_cov = wrench_cov();
  in.pose = f.tip;
  in.pose_cov = pose_covariance(0.005, 0.001);
  FusionOptions o;
  o.forward = options(load());
  const auto r = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_FALSE(r.consistent);
  EXPECT_GT(r.chi2, o.chi2_threshold);
  // The same without the push is consistent.
  in.wrench = a;
  const auto q = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(q.ok);
  EXPECT_TRUE(q.consistent);
  EXPECT_LT(q.chi2, 1e-6);
}

TEST_P(Fusion, WarmStartReachesTheSameEstimate) {
  const auto p = soft_wire();
  const Vec6 a = true_wrench(p);
  const auto f = rod::forward(p, a, options(load()));
  ASSERT_TRUE(f.ok);
  FusionInput in;
  in.wrench = a + rod::denormalise(p, Vec6::Constant(0.1));
  in.wrench_cov = wrench_cov();
  in.pose = f.tip;
  in.pose_cov = pose_covariance(0.005, 0.002);
  FusionOptions o;
  o.forward = options(load());
  const auto cold = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(cold.ok);
  o.seed = cold.a + rod::denormalise(p, Vec6::Constant(0.01));
  const auto warm = fuse_pose_wrench(p, in, o);
  ASSERT_TRUE(warm.ok);
  EXPECT_LT(rod::distance(p, warm.a, cold.a), 1e-5)
      << cold.iterations << " " << warm.iterations << " " << cold.chi2 << " " << warm.chi2 << " "
      << cold.evaluations << " " << warm.evaluations;
  EXPECT_LE(warm.evaluations, cold.evaluations);
}

INSTANTIATE_TEST_SUITE_P(WeightlessAndLoaded, Fusion, ::testing::Bool());

TEST(FusionInput, BadInputIsRefusedWithOneLine) {
  const auto p = soft_wire();
  FusionInput good;
  good.wrench = true_wrench(p);
  good.wrench_cov = wrench_cov();
  good.pose = rod::forward(p, good.wrench).tip;
  good.pose_cov = pose_covariance(0.005, 0.002);
  const auto refused = [&](const FusionInput& in, const rod::WireParams& q, const std::string& word) {
    const auto r = fuse_pose_wrench(q, in);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.error.find(word), std::string::npos) << r.error;
    EXPECT_EQ(r.error.find('\n'), std::string::npos);
  };
  auto in = good;
  in.wrench(3) = std::numeric_limits<double>::quiet_NaN();
  refused(in, p, "wrench is not finite");
  in = good;
  in.wrench_cov(0, 1) = 1.0;  // not symmetric
  refused(in, p, "not symmetric");
  in = good;
  in.pose_cov(2, 2) = -1.0;
  refused(in, p, "not positive definite");
  in = good;
  in.pose.matrix()(0, 3) = std::numeric_limits<double>::infinity();
  refused(in, p, "pose is not finite");
  auto q = p;
  q.L = -1.0;
  refused(good, q, "wire parameters");
  EXPECT_TRUE(fuse_pose_wrench(p, good).ok);
}

}  // namespace
}  // namespace ftwire::estimation
