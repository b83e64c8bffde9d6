#include "ftwire/sim/ft_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ftwire::sim {

Pose FtSensorConfig::default_wire_in_sensor() {
  Mat3 R;  // columns: W's axes in S
  R.col(0) = Vec3::UnitZ();
  R.col(1) = Vec3::UnitX();
  R.col(2) = Vec3::UnitY();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = Vec3(0.0, 0.0, 0.11);
  return T;
}

Mat6 FtSensorConfig::default_cross_talk() {
  Mat6 C = Mat6::Identity();
  // A fixed, asymmetric pattern of ≤ 1 % (force into torque channels is the usual culprit).
  const double pattern[6][6] = {
      {0, 0.004, -0.002, 0.003, -0.006, 0.001}, {-0.003, 0, 0.005, 0.007, 0.002, -0.004},
      {0.002, -0.004, 0, -0.001, 0.003, 0.008}, {0.006, -0.002, 0.001, 0, 0.009, -0.005},
      {-0.004, 0.003, 0.002, -0.007, 0, 0.010}, {0.001, 0.005, -0.003, 0.004, -0.006, 0}};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) C(i, j) += pattern[i][j];
  return C;
}

FtSensorConfig FtSensorConfig::ideal() {
  FtSensorConfig c;
  c.wire_in_sensor = Pose::Identity();
  c.gripper_mass = 0.0;
  c.noise_std.setZero();
  c.bias.setZero();
  c.drift_std.setZero();
  c.cross_talk.setIdentity();
  c.quadratic.setZero();
  c.range.setConstant(1e9);
  c.spike_probability = 0.0;
  return c;
}

FtSensorConfig FtSensorConfig::calibration() const {
  FtSensorConfig c = *this;
  c.spike_probability = 0.0;
  return c;
}

std::optional<std::string> FtSensorConfig::validate() const {
  std::ostringstream os;
  if (!(rate_hz >= 1.0 && rate_hz <= 1000.0)) {
    os << "sensor.rate_hz must be in [1, 1000] Hz, got " << rate_hz;
    return os.str();
  }
  if (!(gripper_mass >= 0.0) || !gripper_cog.allFinite())
    return std::string("sensor.gripper_mass must be >= 0");
  if ((noise_std.array() < 0).any() || (drift_std.array() < 0).any() || (spike_std.array() < 0).any() ||
      !noise_std.allFinite() || !drift_std.allFinite() || !spike_std.allFinite())
    return std::string("sensor: noise_std, drift_std and spike_std must be >= 0");
  if ((range.array() <= 0).any()) return std::string("sensor.range must be > 0 on every channel");
  if (!(spike_probability >= 0.0 && spike_probability <= 1.0))
    return std::string("sensor.spike_probability must be in [0, 1]");
  if (!cross_talk.allFinite() || !bias.allFinite() || !quadratic.allFinite())
    return std::string("sensor: cross_talk, bias and quadratic must be finite");
  const Mat3 R = wire_in_sensor.linear();
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0)
    return std::string("sensor.wire_in_sensor must be a rigid transform");
  return std::nullopt;
}

FtSensor::FtSensor(const FtSensorConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed, 0xf75e75ULL) {}

Vec6 FtSensor::ideal(const Vec6& a, const Vec3& gravity_wire) const {
  const Mat3 R = config_.wire_in_sensor.linear();
  const Vec3 p = config_.wire_in_sensor.translation();
  Vec6 x;
  const Vec3 f = R * a.tail<3>();
  x.head<3>() = R * a.head<3>() + p.cross(f);
  x.tail<3>() = f;
  const Vec3 fg = config_.gripper_mass * (R * gravity_wire);
  x.head<3>() += config_.gripper_cog.cross(fg);
  x.tail<3>() += fg;
  return x;
}

std::int64_t FtSensor::period_ns() const {
  return static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
}

WrenchSample FtSensor::sample(const Vec6& a, const Vec3& gravity_wire, std::int64_t stamp_ns) {
  WrenchSample s;
  s.stamp_ns = stamp_ns;
  Vec6 x = ideal(a, gravity_wire);
  x += config_.quadratic.cwiseProduct(x.cwiseAbs2());
  x = config_.cross_talk * x;
  if (last_stamp_ && stamp_ns > *last_stamp_) {
    const double dt = 1e-9 * static_cast<double>(stamp_ns - *last_stamp_);
    for (int i = 0; i < 6; ++i) drift_(i) += rng_.normal(0.0, config_.drift_std(i) * std::sqrt(dt));
  }
  last_stamp_ = stamp_ns;
  x += config_.bias + drift_;
  for (int i = 0; i < 6; ++i) x(i) += rng_.normal(0.0, config_.noise_std(i));
  if (rng_.bernoulli(config_.spike_probability)) {
    s.spike = true;
    for (int i = 0; i < 6; ++i) x(i) += rng_.normal(0.0, config_.spike_std(i));
  }
  for (int i = 0; i < 6; ++i) {
    if (std::abs(x(i)) >= config_.range(i)) {
      x(i) = std::copysign(config_.range(i), x(i));
      s.saturated = true;
    }
  }
  s.wrench = x;
  return s;
}

}  // namespace ftwire::sim
