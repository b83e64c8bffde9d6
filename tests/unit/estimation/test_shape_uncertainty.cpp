/// Per-point shape uncertainty (estimation/shape_uncertainty.hpp, WireShape.point_std): the
/// closed form on a hand-made Jacobian, refusals of a bad covariance, the backends' point
/// Jacobians against finite differences, and — the point of it — the predicted σ_k against the
/// spread of shapes estimated from repeated noisy samples of the simulator's F/T sensor at rest
/// (within 20 %), with Σ_a from the sensor's noise model and with the samples' own covariance.
#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/estimation/shape_uncertainty.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sim/recording.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::estimation {
namespace {

using geometry::Mat6;

TEST(ShapeUncertainty, ClosedFormAndRefusals) {
  PointJacobian J = PointJacobian::Zero();
  J(0, 3) = 2.0;  // x moves 2 m per N of f_x
  J(1, 1) = 0.5;  // y moves 0.5 m per N·m of τ_y
  J(2, 4) = -1.0;
  const Vec6 s = (Vec6() << 0.01, 0.02, 0.03, 0.1, 0.2, 0.3).finished();
  const auto out = point_std({PointJacobian::Zero(), J}, diagonal_covariance(s));
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_NEAR(out[1], std::sqrt(std::pow(2.0 * 0.1, 2) + std::pow(0.5 * 0.02, 2) + std::pow(0.2, 2)), 1e-15);
  // A correlation between f_x and f_y enters through the off-diagonal term.
  Mat6 c = diagonal_covariance(s);
  PointJacobian K = PointJacobian::Zero();
  K(0, 3) = 1.0;
  K(0, 4) = 1.0;
  c(3, 4) = c(4, 3) = 0.5 * 0.1 * 0.2;
  EXPECT_NEAR(point_std({K}, c)[0], std::sqrt(0.01 + 0.04 + 2 * 0.01), 1e-15);
  Mat6 bad = c;
  bad(0, 0) = std::nan("");
  EXPECT_TRUE(point_std({J}, bad).empty());
  bad = c;
  bad(3, 4) = 0.0;  // not symmetric
  EXPECT_TRUE(point_std({J}, bad).empty());
  bad = -c;  // negative definite
  EXPECT_TRUE(point_std({J}, bad).empty());
  PointJacobian nanj = J;
  nanj(0, 0) = std::nan("");
  EXPECT_TRUE(point_std({nanj}, c).empty());
}

TEST(ShapeUncertainty, BackendPointJacobiansMatchFiniteDifferences) {
  rod::WireParams p;
  p.c = Vec3(0.214, 0.278, 0.278);
  p.L = 0.82;
  ShapeOptions o;
  o.points = 21;
  o.stability = false;
  o.point_jacobians = true;
  o.line_density_kg_m = 0.04559;
  o.gravity_base = Vec3(0.0, -9.80665, 0.0);
  const Vec6 a = rod::denormalise(p, (Vec6() << 0.2, 1.0, -0.5, -2.0, 1.5, 2.5).finished());
  AnalyticBackend an(p, o);
  LoadedBackend lo(p, o);
  for (ShapeBackend* b : {static_cast<ShapeBackend*>(&an), static_cast<ShapeBackend*>(&lo)}) {
    const ShapeEstimate e = b->estimate(a);
    ASSERT_TRUE(e.ok) << e.error;
    ASSERT_EQ(e.point_jacobians.size(), 21u) << b->model();
    for (int i = 0; i < 6; ++i) {
      const double h = i < 3 ? 1e-6 : 1e-5;
      Vec6 da = Vec6::Zero();
      da(i) = h;
      const ShapeEstimate ep = b->estimate(a + da), em = b->estimate(a - da);
      for (std::size_t k = 0; k < 21; k += 5) {
        const Vec3 fd = (ep.points[k] - em.points[k]) / (2 * h);
        EXPECT_LT((fd - e.point_jacobians[k].col(i)).norm(), 1e-4 * (1.0 + fd.norm()))
            << b->model() << " point " << k << " axis " << i;
      }
    }
  }
}

/// The simulated sensor at rest: σ_k predicted from Σ_a against the RMS spread of the shapes of
/// 400 noisy samples (loaded model with the simulator's wire and gravity: the model matches).
TEST(ShapeUncertainty, PredictedStdMatchesTheSpreadOverNoisySimulatedSamples) {
  sim::WorldConfig wc = sim::WorldConfig::from_preset("nitinol-3mm-820");
  wc.seed = 11;
  wc.sensor.drift_std.setZero();
  wc.sensor.spike_probability = 0.0;
  sim::World world(wc);
  sensing::PipelineConfig pc = sim::pipeline_config_for(wc.sensor, wc.gravity);
  sensing::Pipeline pipeline(pc);
  const Mat3 R = world.ground_truth().base_in_world.linear();
  pipeline.set_base_orientation(R);
  std::vector<Vec6> w;
  std::uint64_t seq = 0;
  while (w.size() < 400) {
    world.step(0.01);
    for (const auto& s : world.take_wrench_samples()) {
      sensing::WrenchSample x;
      x.stamp_ns = s.stamp_ns;
      x.sequence = ++seq;
      x.wrench = s.wrench;
      const auto ps = pipeline.process(x);
      if (sensing::is_valid(ps.flags)) w.push_back(ps.wrench);
    }
  }
  Vec6 mean = Vec6::Zero();
  for (const auto& x : w) mean += x;
  mean /= static_cast<double>(w.size());
  Mat6 emp = Mat6::Zero();
  for (const auto& x : w) emp += (x - mean) * (x - mean).transpose();
  emp /= static_cast<double>(w.size() - 1);
  // Σ_a from the noise model: noise N(0, diag σ²) is added in the SENSOR frame after cross-talk,
  // so Σ_a = G diag(σ²) Gᵀ with G the pipeline's (affine) map sensor → wire frame, by differences.
  pc.faults.spike_enabled = false;
  Mat6 G;
  {
    sensing::Pipeline lin(pc);
    lin.set_base_orientation(R);
    Vec6 s0 = Vec6::Zero();
    s0(5) = 3.0;
    sensing::WrenchSample x;
    x.wrench = s0;
    x.stamp_ns = x.sequence = 1;
    const Vec6 w0 = lin.process(x).wrench;
    for (int i = 0; i < 6; ++i) {
      x.wrench = s0 + 1e-3 * Vec6::Unit(i);
      x.stamp_ns = x.sequence = 2 + i;
      G.col(i) = (lin.process(x).wrench - w0) / 1e-3;
    }
  }
  const Mat6 model_cov = G * diagonal_covariance(wc.sensor.noise_std) * G.transpose();

  ShapeOptions o;
  o.points = 41;
  o.stability = false;
  o.point_jacobians = true;
  o.line_density_kg_m = wc.wire.rho_a;
  o.gravity_base = world.gravity_base();
  LoadedBackend backend(wc.wire.params(), o);
  const ShapeEstimate at_mean = backend.estimate(mean);
  ASSERT_TRUE(at_mean.ok) << at_mean.error;
  const auto predicted_model = point_std(at_mean.point_jacobians, model_cov);
  const auto predicted_emp = point_std(at_mean.point_jacobians, emp);
  ASSERT_EQ(predicted_model.size(), 41u);
  ASSERT_EQ(predicted_emp.size(), 41u);
  std::vector<Vec3> sum(41, Vec3::Zero());
  std::vector<std::vector<Vec3>> shapes;
  for (const auto& x : w) {
    const ShapeEstimate e = backend.estimate(x);
    ASSERT_TRUE(e.ok) << e.error;
    for (std::size_t k = 0; k < 41; ++k) sum[k] += e.points[k];
    shapes.push_back(e.points);
  }
  double worst = 0.0;
  for (std::size_t k = 4; k < 41; ++k) {
    const Vec3 c = sum[k] / static_cast<double>(shapes.size());
    double s2 = 0.0;
    for (const auto& s : shapes) s2 += (s[k] - c).squaredNorm();
    const double spread = std::sqrt(s2 / static_cast<double>(shapes.size() - 1));
    EXPECT_NEAR(predicted_model[k] / spread, 1.0, 0.2) << "point " << k << ": spread " << spread;
    EXPECT_NEAR(predicted_emp[k] / spread, 1.0, 0.2) << "point " << k;
    worst = std::max(worst, std::abs(predicted_model[k] / spread - 1.0));
    if (k == 40)
      std::printf(
          "[ measured ] tip: spread %.3f mm, predicted %.3f mm (noise model), %.3f mm (sample cov); "
          "worst ratio error %.1f %%\n",
          1e3 * spread, 1e3 * predicted_model[k], 1e3 * predicted_emp[k], 100 * worst);
  }
  EXPECT_EQ(predicted_model[0], 0.0);  // the base point is held
  EXPECT_GT(predicted_model[40], predicted_model[10]);
}

}  // namespace
}  // namespace ftwire::estimation
