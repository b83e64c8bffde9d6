// Closed-form tests of the single processing steps.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sensing/fault_detector.hpp"
#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/frame_transform.hpp"
#include "ftwire/sensing/gravity_compensation.hpp"
#include "ftwire/sensing/low_pass_filter.hpp"
#include "ftwire/sensing/tare.hpp"

namespace ftwire::sensing {
namespace {

constexpr double kG = 9.80665;

Vec6 wrench(double tx, double ty, double tz, double fx, double fy, double fz) {
  return (Vec6() << tx, ty, tz, fx, fy, fz).finished();
}

// ---------------------------------------------------------------- gravity compensation
TEST(GravityCompensation, SensorUprightHandComputed) {
  GravityConfig c;
  c.enabled = true;
  c.mass_kg = 0.5;
  c.cog_m = Vec3(0.01, 0.02, 0.05);
  const GravityCompensation g(c);
  // Sensor axes aligned with the world: weight (0, 0, −m g); τ = c × f.
  const Vec6 load = g.load(Mat3::Identity());
  const double w = 0.5 * kG;
  const Vec6 expected = wrench(0.02 * -w, -0.01 * -w, 0.0, 0.0, 0.0, -w);
  EXPECT_LT((load - expected).norm(), 1e-12);
}

TEST(GravityCompensation, UpsideDownAndTiltedHandComputed) {
  GravityConfig c;
  c.enabled = true;
  c.mass_kg = 0.3;
  c.cog_m = Vec3(0.0, 0.0, 0.1);
  const GravityCompensation g(c);
  const double w = 0.3 * kG;
  // Upside down (180° about world x): the weight points along +z of the sensor, through the
  // cog on the z axis → no torque.
  const Mat3 Rx = geometry::exp_so3(Vec3(std::numbers::pi, 0, 0));
  EXPECT_LT((g.load(Rx) - wrench(0, 0, 0, 0, 0, w)).norm(), 1e-12);
  // 90° about world y: Rᵀ g = (m g along sensor +x); τ = (0,0,0.1) × (w,0,0) = (0, 0.1 w, 0).
  const Mat3 Ry = geometry::exp_so3(Vec3(0, std::numbers::pi / 2, 0));
  EXPECT_LT((g.load(Ry) - wrench(0, 0.1 * w, 0, w, 0, 0)).norm(), 1e-12);
  // Compensation removes exactly the load and keeps the rest.
  const Vec6 ext = wrench(0.01, -0.02, 0.03, 1, 2, 3);
  EXPECT_LT((g.apply(ext + g.load(Ry), Ry) - ext).norm(), 1e-12);
}

TEST(GravityCompensation, WeightMagnitudeInvariantOverOrientations) {
  GravityConfig c;
  c.enabled = true;
  c.mass_kg = 1.2;
  c.cog_m = Vec3(0.03, -0.01, 0.07);
  const GravityCompensation g(c);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 50; ++k) {
    const Mat3 R = geometry::exp_so3(Vec3(n(rng), n(rng), n(rng)));
    const Vec6 l = g.load(R);
    EXPECT_NEAR(l.tail<3>().norm(), 1.2 * kG, 1e-9);
    EXPECT_NEAR(l.head<3>().dot(l.tail<3>()), 0.0, 1e-9);  // τ = c × f ⟂ f
    // World force is constant: R f = m g_world.
    EXPECT_LT((R * l.tail<3>() - 1.2 * Vec3(0, 0, -kG)).norm(), 1e-9);
  }
}

TEST(GravityCompensation, DisabledIsZeroAndBadConfigThrows) {
  GravityConfig c;
  c.mass_kg = 2.0;
  EXPECT_EQ(GravityCompensation(c).load(Mat3::Identity()), Vec6::Zero());
  c.mass_kg = -1.0;
  EXPECT_THROW(GravityCompensation{c}, std::invalid_argument);
  c.mass_kg = std::nan("");
  EXPECT_THROW(GravityCompensation{c}, std::invalid_argument);
}

// ---------------------------------------------------------------- frame transform
TEST(FrameTransform, ReferenceHardwareLeverArmHandComputed) {
  const FrameTransform t(FrameTransformConfig::reference_hardware());
  // Axial force along sensor z = wire x: no moment about the wire's base point.
  EXPECT_LT((t.apply(wrench(0, 0, 0, 0, 0, 1)) - wrench(0, 0, 0, 1, 0, 0)).norm(), 1e-12);
  // 1 N along sensor x = wire y, 0.11 m behind the base point: τ' = p × f = (−0.11,0,0)×(0,1,0).
  EXPECT_LT((t.apply(wrench(0, 0, 0, 1, 0, 0)) - wrench(0, 0, -0.11, 0, 1, 0)).norm(), 1e-12);
  // 2 N along sensor y = wire z: τ' = (−0.11,0,0)×(0,0,2) = (0, 0.22, 0).
  EXPECT_LT((t.apply(wrench(0, 0, 0, 0, 2, 0)) - wrench(0, 0.22, 0, 0, 0, 2)).norm(), 1e-12);
  // A pure torque about sensor z is a torsion about wire x.
  EXPECT_LT((t.apply(wrench(0, 0, 0.5, 0, 0, 0)) - wrench(0.5, 0, 0, 0, 0, 0)).norm(), 1e-12);
}

TEST(FrameTransform, GeneralMatchesTauPlusPCrossF) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 20; ++k) {
    FrameTransformConfig c;
    c.R_wire_sensor = geometry::exp_so3(Vec3(n(rng), n(rng), n(rng)));
    c.p_wire_sensor = Vec3(n(rng), n(rng), n(rng)) * 0.1;
    const FrameTransform t(c);
    const Vec6 w = wrench(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng));
    const Vec3 f = c.R_wire_sensor * w.tail<3>();
    const Vec3 tau = c.R_wire_sensor * w.head<3>() + c.p_wire_sensor.cross(f);
    const Vec6 out = t.apply(w);
    EXPECT_LT((out.head<3>() - tau).norm(), 1e-12);
    EXPECT_LT((out.tail<3>() - f).norm(), 1e-12);
    // Duality with the adjoint: power ⟨w_wire, ξ_wire⟩ = ⟨w_sensor, ξ_sensor⟩ for a twist ξ
    // of the rigid body given in the wire frame, ξ_sensor = Ad_{T_sw} ξ_wire.
    const Pose T_ws = geometry::make_pose(c.R_wire_sensor, c.p_wire_sensor);
    const Vec6 xi_w = wrench(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng));
    const Vec6 xi_s = geometry::adjoint(T_ws.inverse()) * xi_w;
    EXPECT_NEAR(out.dot(xi_w), w.dot(xi_s), 1e-10);
  }
}

TEST(FrameTransform, RejectsNonRotation) {
  FrameTransformConfig c;
  c.R_wire_sensor = Mat3::Identity() * 2.0;
  EXPECT_THROW(FrameTransform{c}, std::invalid_argument);
  c.R_wire_sensor = -Mat3::Identity();  // reflection
  EXPECT_THROW(FrameTransform{c}, std::invalid_argument);
}

// ---------------------------------------------------------------- tare
TEST(Tare, AveragesNValidSamplesAndFlagsWhileCollecting) {
  TareConfig c;
  c.samples = 4;
  Tare t(c);
  EXPECT_FALSE(t.in_progress());
  t.request();
  const Vec6 b = wrench(0.1, 0.2, 0.3, 1, 2, 3);
  for (int k = 0; k < 3; ++k) {
    std::uint32_t flags = 0;
    const Vec6 out = t.apply(b + Vec6::Constant(k % 2 ? 0.01 : -0.01), flags);
    EXPECT_TRUE(flags & kFlagTaring);
    EXPECT_EQ(out, b + Vec6::Constant(k % 2 ? 0.01 : -0.01));  // previous (zero) bias meanwhile
  }
  std::uint32_t bad = kFlagSpike;
  t.apply(Vec6::Constant(100.0), bad);  // invalid sample: not averaged
  EXPECT_TRUE(t.in_progress());
  std::uint32_t flags = 0;
  t.apply(b + Vec6::Constant(0.01), flags);  // 4th valid sample completes the tare
  EXPECT_FALSE(flags & kFlagTaring);
  EXPECT_FALSE(t.in_progress());
  EXPECT_LT((t.bias() - b).norm(), 1e-12);
  flags = 0;
  EXPECT_LT(t.apply(b, flags).norm(), 1e-12);
  EXPECT_THROW(Tare(TareConfig{0, Vec6::Zero()}), std::invalid_argument);
}

// ---------------------------------------------------------------- low-pass filter
class FilterTest : public ::testing::TestWithParam<FilterType> {};

TEST_P(FilterTest, DcGainOneAndMinus3dBAtCutoff) {
  for (const double rate : {100.0, 1000.0}) {
    for (const double fc : {2.0, 10.0, 0.3 * rate}) {
      const LowPassFilter f({GetParam(), fc, rate});
      EXPECT_NEAR(std::abs(f.response(0.0)), 1.0, 1e-12);
      EXPECT_NEAR(std::abs(f.response(fc)), 1.0 / std::sqrt(2.0), 1e-12) << "fc " << fc << " rate " << rate;
      EXPECT_LT(std::abs(f.response(0.45 * rate)), 1.0 / std::sqrt(2.0));
    }
  }
}

TEST_P(FilterTest, SimulatedSineAtCutoffAndStep) {
  const double rate = 1000.0, fc = 20.0;
  LowPassFilter f({GetParam(), fc, rate});
  // Step from the initial value: starts without a transient, converges to the new value.
  EXPECT_LT((f.apply(Vec6::Constant(2.0)) - Vec6::Constant(2.0)).norm(), 1e-12);
  Vec6 y;
  for (int k = 0; k < 2000; ++k) y = f.apply(Vec6::Constant(5.0));
  EXPECT_LT((y - Vec6::Constant(5.0)).norm(), 1e-9);
  // Sine at the cutoff: steady-state amplitude 1/√2.
  f.reset();
  double peak = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double x = std::sin(2.0 * std::numbers::pi * fc * k / rate);
    y = f.apply(Vec6::Constant(x));
    if (k > n / 2) peak = std::max(peak, std::abs(y(0)));
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Types, FilterTest,
                         ::testing::Values(FilterType::kFirstOrder, FilterType::kButterworth2));

TEST(LowPassFilter, ButterworthRollsOffFasterThanFirstOrder) {
  const LowPassFilter f1({FilterType::kFirstOrder, 10.0, 1000.0});
  const LowPassFilter f2({FilterType::kButterworth2, 10.0, 1000.0});
  // Near the analogue values at 10·fc: 1/√101 and 1/√10001.
  EXPECT_NEAR(std::abs(f1.response(100.0)), 1.0 / std::sqrt(101.0), 0.01);
  EXPECT_NEAR(std::abs(f2.response(100.0)), 1.0 / std::sqrt(10001.0), 0.002);
}

TEST(LowPassFilter, RejectsCutoffAboveNyquistAndNone) {
  EXPECT_THROW(LowPassFilter({FilterType::kButterworth2, 60.0, 100.0}), std::invalid_argument);
  EXPECT_THROW(LowPassFilter({FilterType::kFirstOrder, 0.0, 100.0}), std::invalid_argument);
  LowPassFilter none({FilterType::kNone, 1e9, -1.0});  // unused values are not checked
  EXPECT_EQ(none.apply(Vec6::Constant(3.0)), Vec6::Constant(3.0));
}

// ---------------------------------------------------------------- fault detector
WrenchSample sample(std::int64_t t_ns, const Vec6& w) {
  WrenchSample s;
  s.stamp_ns = t_ns;
  s.wrench = w;
  return s;
}

TEST(FaultDetector, NonFiniteFlagged) {
  FaultDetector d;
  std::uint8_t sat = 0;
  Vec6 w = Vec6::Zero();
  w(2) = std::nan("");
  EXPECT_EQ(d.check(sample(0, w), sat), kFlagNonFinite);
  w(2) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(d.check(sample(1, w), sat), kFlagNonFinite);
  EXPECT_EQ(d.check(sample(2, Vec6::Zero()), sat), 0u);
}

TEST(FaultDetector, SaturationPerAxis) {
  FaultConfig c;
  c.saturation = wrench(1, 1, 1, 10, 10, 20);
  FaultDetector d(c);
  std::uint8_t sat = 0;
  EXPECT_EQ(d.check(sample(0, wrench(0.5, 0, 0, 9, 0, 19)), sat), 0u);
  EXPECT_EQ(sat, 0);
  EXPECT_EQ(d.check(sample(1, wrench(0, -1.0, 0, 0, 0, 25)), sat), kFlagSaturated);
  EXPECT_EQ(sat, (1 << 1) | (1 << 5));
}

TEST(FaultDetector, SpikeFlaggedStepAcceptedAfterHalfWindow) {
  FaultConfig c;
  c.spike_window = 7;
  FaultDetector d(c);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0, 0.005);
  std::uint8_t sat = 0;
  std::int64_t t = 0;
  auto noisy = [&](double level) {
    Vec6 w = Vec6::Constant(level);
    for (int i = 0; i < 6; ++i) w(i) += n(rng);
    return w;
  };
  for (int k = 0; k < 50; ++k) EXPECT_EQ(d.check(sample(t++, noisy(1.0)), sat), 0u) << k;
  // Isolated outlier on f_y.
  Vec6 spike = noisy(1.0);
  spike(4) += 2.0;
  EXPECT_EQ(d.check(sample(t++, spike), sat), kFlagSpike);
  EXPECT_EQ(d.check(sample(t++, noisy(1.0)), sat), 0u);
  // Step of 2 on every axis: flagged until the median moves (≤ window/2 + 1 samples).
  int flagged = 0;
  for (int k = 0; k < 20; ++k) flagged += (d.check(sample(t++, noisy(3.0)), sat) & kFlagSpike) ? 1 : 0;
  EXPECT_GE(flagged, 1);
  EXPECT_LE(flagged, 4);
}

TEST(FaultDetector, Stale) {
  FaultConfig c;
  c.stale_timeout_s = 0.1;
  FaultDetector d(c);
  EXPECT_FALSE(d.is_stale(1'000'000'000));  // nothing seen, clock not started
  d.start_clock(0);
  EXPECT_TRUE(d.is_stale(200'000'000));
  std::uint8_t sat = 0;
  d.check(sample(1'000'000'000, Vec6::Zero()), sat);
  EXPECT_FALSE(d.is_stale(1'050'000'000));
  EXPECT_TRUE(d.is_stale(1'100'000'001));
}

TEST(FaultDetector, BadConfig) {
  FaultConfig c;
  c.spike_window = 2;
  EXPECT_THROW(FaultDetector{c}, std::invalid_argument);
  c = {};
  c.saturation(3) = -1;
  EXPECT_THROW(FaultDetector{c}, std::invalid_argument);
  c = {};
  c.stale_timeout_s = 0;
  EXPECT_THROW(FaultDetector{c}, std::invalid_argument);
}

TEST(Flags, ToString) {
  EXPECT_EQ(flags_to_string(0), "ok");
  EXPECT_EQ(flags_to_string(kFlagSpike | kFlagStale), "spike|stale");
  EXPECT_FALSE(is_valid(kFlagSaturated));
  EXPECT_TRUE(is_valid(kFlagGap | kFlagMalformed | kFlagTaring));
}

}  // namespace
}  // namespace ftwire::sensing
