/// F/T sensor model: frames, weight, and statistics against the configuration.
#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/sim/ft_sensor.hpp"

namespace ftwire::sim {
namespace {

Vec6 vec6(double a, double b, double c, double d, double e, double f) {
  return (Vec6() << a, b, c, d, e, f).finished();
}

TEST(FtSensor, DefaultFrameMovesTheWrenchToTheSensor) {
  FtSensorConfig cfg = FtSensorConfig::ideal();
  cfg.wire_in_sensor = FtSensorConfig::default_wire_in_sensor();
  FtSensor s(cfg, 1);
  // Axial force along the wire (W x) = sensor z, no moment arm.
  EXPECT_TRUE(s.ideal(vec6(0, 0, 0, 1, 0, 0), Vec3::Zero()).isApprox(vec6(0, 0, 0, 0, 0, 1)));
  // Lateral force along W y = S x at 0.11 m along S z: τ = (0, 0, 0.11) × (1, 0, 0) = (0, 0.11, 0).
  EXPECT_TRUE(s.ideal(vec6(0, 0, 0, 0, 1, 0), Vec3::Zero()).isApprox(vec6(0, 0.11, 0, 1, 0, 0)));
  // Pure torque about W z = S y.
  EXPECT_TRUE(s.ideal(vec6(0, 0, 0.2, 0, 0, 0), Vec3::Zero()).isApprox(vec6(0, 0.2, 0, 0, 0, 0)));
}

TEST(FtSensor, GripperWeightTurnsWithTheBase) {
  FtSensorConfig cfg = FtSensorConfig::ideal();
  cfg.gripper_mass = 0.5;
  cfg.gripper_cog = Vec3(0.01, 0, 0.05);
  FtSensor s(cfg, 1);
  const Vec3 g1(0, 0, -9.81), g2(-9.81, 0, 0);
  const Vec6 w1 = s.ideal(Vec6::Zero(), g1), w2 = s.ideal(Vec6::Zero(), g2);
  EXPECT_TRUE(w1.tail<3>().isApprox(0.5 * g1));
  EXPECT_TRUE(w2.tail<3>().isApprox(0.5 * g2));
  EXPECT_TRUE(w1.head<3>().isApprox(cfg.gripper_cog.cross(0.5 * g1)));
  EXPECT_TRUE(w2.head<3>().isApprox(cfg.gripper_cog.cross(0.5 * g2)));
}

TEST(FtSensor, NoiseAndBiasStatisticsMatchTheConfig) {
  FtSensorConfig cfg;  // defaults, but no drift/spikes so that samples are i.i.d.
  cfg.drift_std.setZero();
  cfg.spike_probability = 0.0;
  FtSensor s(cfg, 42);
  const Vec6 a = vec6(0.05, -0.1, 0.02, 0.5, 0.3, -0.8);
  const Vec3 g(0, 0, -9.81);
  Vec6 x = s.ideal(a, g);
  x += cfg.quadratic.cwiseProduct(x.cwiseAbs2());
  const Vec6 expected = cfg.cross_talk * x + cfg.bias;
  const int n = 40000;
  Vec6 sum = Vec6::Zero(), sq = Vec6::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec6 y = s.sample(a, g, (k + 1) * s.period_ns()).wrench;
    sum += y;
    sq += y.cwiseAbs2();
  }
  const Vec6 mean = sum / n;
  const Vec6 var = sq / n - mean.cwiseAbs2();
  for (int i = 0; i < 6; ++i) {
    const double sd = cfg.noise_std(i);
    EXPECT_NEAR(mean(i), expected(i), 5.0 * sd / std::sqrt(n)) << "channel " << i;
    EXPECT_NEAR(std::sqrt(var(i)), sd, 0.03 * sd) << "channel " << i;  // σ̂ error ≈ σ/√(2n) = 0.35 %
  }
}

TEST(FtSensor, DriftIsARandomWalkOfTheConfiguredIntensity) {
  FtSensorConfig cfg = FtSensorConfig::ideal();
  cfg.drift_std = Vec6::Constant(0.01);
  const int sensors = 400, steps = 100;  // 10 s at 10 Hz
  double sq = 0.0;
  for (int j = 0; j < sensors; ++j) {
    FtSensor s(cfg, 1000 + j);
    for (int k = 0; k <= steps; ++k) s.sample(Vec6::Zero(), Vec3::Zero(), k * 100'000'000LL);
    sq += s.offset().squaredNorm() / 6.0;
  }
  // E[d²] = σ²·T = 1e-4·10 = 1e-3; estimator over 2400 channels: ±3 % (1σ), allow 12 %.
  EXPECT_NEAR(sq / sensors, 1e-3, 1.2e-4);
}

TEST(FtSensor, SpikesSaturationAndNonLinearity) {
  FtSensorConfig cfg = FtSensorConfig::ideal();
  cfg.spike_probability = 0.01;
  cfg.spike_std = Vec6::Constant(1.0);
  FtSensor s(cfg, 7);
  int spikes = 0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) spikes += s.sample(Vec6::Zero(), Vec3::Zero(), k + 1).spike ? 1 : 0;
  EXPECT_NEAR(spikes, 0.01 * n, 5 * std::sqrt(0.01 * n));  // binomial, 5σ
  // Calibration runs have no spikes.
  FtSensor cal(cfg.calibration(), 7);
  for (int k = 0; k < 10000; ++k) ASSERT_FALSE(cal.sample(Vec6::Zero(), Vec3::Zero(), k + 1).spike);
  // Saturation clamps and flags.
  FtSensorConfig sat = FtSensorConfig::ideal();
  sat.range = Vec6::Constant(1.0);
  FtSensor ss(sat, 1);
  const WrenchSample w = ss.sample(vec6(0, 0, 0, 5, -0.5, -3), Vec3::Zero(), 1);
  EXPECT_TRUE(w.saturated);
  EXPECT_TRUE(w.wrench.isApprox(vec6(0, 0, 0, 1, -0.5, -1)));
  // Quadratic non-linearity y = x + κ x².
  FtSensorConfig q = FtSensorConfig::ideal();
  q.quadratic = Vec6::Constant(0.01);
  FtSensor sq(q, 1);
  EXPECT_NEAR(sq.sample(vec6(0, 0, 0, 3, 0, 0), Vec3::Zero(), 1).wrench(3), 3 + 0.09, 1e-12);
  EXPECT_NEAR(sq.sample(vec6(0, 0, 0, -3, 0, 0), Vec3::Zero(), 2).wrench(3), -3 + 0.09, 1e-12);
}

TEST(FtSensor, ReproducibleUnderSeed) {
  FtSensorConfig cfg;
  FtSensor a(cfg, 5), b(cfg, 5), c(cfg, 6);
  bool differs = false;
  for (int k = 1; k < 100; ++k) {
    const Vec6 w = vec6(0.01, 0, 0, 0.3, 0, 0);
    const WrenchSample sa = a.sample(w, Vec3(0, 0, -9.81), k * a.period_ns());
    const WrenchSample sb = b.sample(w, Vec3(0, 0, -9.81), k * b.period_ns());
    const WrenchSample sc = c.sample(w, Vec3(0, 0, -9.81), k * c.period_ns());
    ASSERT_TRUE(sa.wrench == sb.wrench);
    differs = differs || !(sa.wrench == sc.wrench);
  }
  EXPECT_TRUE(differs);
  EXPECT_FALSE(FtSensorConfig{.rate_hz = 2000}.validate() == std::nullopt);
}

}  // namespace
}  // namespace ftwire::sim
