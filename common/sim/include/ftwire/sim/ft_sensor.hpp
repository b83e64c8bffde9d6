#pragma once
/// @file Model of the 6-axis F/T sensor between the base arm's flange and the base gripper.
///
/// Pipeline for one sample (sensor frame S, torque first, N·m and N):
///   1. ideal  x = Ad*(T_SW)·a + gripper weight: the wire's wrench a (base wire frame W, at W's
///      origin) moved to S: f_S = R_SW f_W, τ_S = R_SW τ_W + p_SW × f_S; plus the gripper mass m
///      at its centre of gravity c_S: f = m·g_S, τ = c_S × f (g_S: gravity in S, so the gripper's
///      weight turns with the base orientation);
///   2. quadratic non-linearity  x_i ← x_i + κ_i·x_i²  (a linear calibration cannot absorb it);
///   3. cross-talk  x ← C·x;
///   4. bias + drift  x ← x + b0 + d(t), d a random walk, E[d(t)²] = σ_d²·t;
///   5. white noise  x ← x + N(0, σ²) per channel;
///   6. rare spikes  with probability p per sample, x ← x + N(0, s²) on every channel;
///   7. saturation  x_i clamped to ±range_i (the sample is flagged).
///
/// Defaults, a sensor of the Bota SensONE class (figures quoted by the project brief, not checked
/// against a datasheet): noise σ = 0.002 N·m (torque), 0.05 N (force); range ±10 N·m, ±250 N
/// (assumed); drift 2·10⁻⁴ N·m/√s and 5·10⁻³ N/√s (≈ one noise σ after 100 s, thermal-drift
/// order); cross-talk ≤ 1 % off-diagonal; κ = 2·10⁻³ 1/N and 2·10⁻² 1/(N·m) (0.2 % of a 1 N
/// reading, 20 % at 100 N); spikes 10⁻⁴ per sample with σ_spike = 50 σ. Rate 100 Hz
/// (1–1000 Hz accepted). Sensor frame: z along the wire, the wire frame's origin 0.11 m along S's z.
/// Seeded: the same seed gives the same samples on every platform (rng.hpp).
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/sim/rng.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

struct FtSensorConfig {
  /// Pose of the base wire frame W in the sensor frame S (T_SW). Default: W's x = S's z,
  /// W's y = S's x, W's z = S's y, W's origin at (0, 0, 0.11) m in S.
  Pose wire_in_sensor = default_wire_in_sensor();
  double gripper_mass = 0.35;        ///< mass between sensor and wire, kg
  Vec3 gripper_cog{0.0, 0.0, 0.06};  ///< its centre of gravity in S, m
  double rate_hz = 100.0;            ///< sample rate, Hz (1…1000)
  Vec6 noise_std = (Vec6() << 0.002, 0.002, 0.002, 0.05, 0.05, 0.05).finished();  ///< N·m, N
  Vec6 bias = (Vec6() << 0.012, -0.008, 0.004, 0.35, -0.22, 0.6).finished();      ///< N·m, N
  Vec6 drift_std = (Vec6() << 2e-4, 2e-4, 2e-4, 5e-3, 5e-3, 5e-3).finished();     ///< per √s
  /// Cross-talk matrix C (dimensionless in the torque-first layout). Default: identity plus a
  /// fixed off-diagonal pattern of ≤ 1 %.
  Mat6 cross_talk = default_cross_talk();
  Vec6 quadratic = (Vec6() << 2e-2, 2e-2, 2e-2, 2e-3, 2e-3, 2e-3).finished();  ///< κ, 1/(N·m), 1/N
  Vec6 range = (Vec6() << 10.0, 10.0, 10.0, 250.0, 250.0, 250.0).finished();   ///< saturation, N·m, N
  double spike_probability = 1e-4;                                             ///< per sample
  Vec6 spike_std = (Vec6() << 0.1, 0.1, 0.1, 2.5, 2.5, 2.5).finished();        ///< N·m, N

  static Pose default_wire_in_sensor();
  static Mat6 default_cross_talk();
  /// An ideal sensor: no weight, bias, drift, cross-talk, non-linearity, noise, spikes (same frame).
  static FtSensorConfig ideal();
  /// Calibration runs: spikes off, everything else unchanged.
  [[nodiscard]] FtSensorConfig calibration() const;
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// One published sample: raw wrench in the SENSOR frame, torque first.
struct WrenchSample {
  std::int64_t stamp_ns = 0;
  Vec6 wrench = Vec6::Zero();  ///< (τ, f) in S, N·m and N
  bool saturated = false;      ///< a channel hit ±range
  bool spike = false;          ///< a spike was injected (for tests; a real sensor does not say)
};

class FtSensor {
 public:
  FtSensor(const FtSensorConfig& config, std::uint64_t seed);

  /// Step 1 only: the wrench the mounted load exerts on the sensor, in S (no errors).
  /// `a` in the base wire frame; `gravity_wire` = g in the base wire frame, m/s².
  [[nodiscard]] Vec6 ideal(const Vec6& a, const Vec3& gravity_wire) const;
  /// A full sample at `stamp_ns` (drift advanced from the previous sample's stamp).
  WrenchSample sample(const Vec6& a, const Vec3& gravity_wire, std::int64_t stamp_ns);
  /// Sample period, ns.
  [[nodiscard]] std::int64_t period_ns() const;
  /// Current bias + drift, S, (N·m, N) (ground truth for sensing tests).
  [[nodiscard]] Vec6 offset() const { return config_.bias + drift_; }
  [[nodiscard]] const FtSensorConfig& config() const { return config_; }

 private:
  FtSensorConfig config_;
  Rng rng_;
  Vec6 drift_ = Vec6::Zero();
  std::optional<std::int64_t> last_stamp_;
};

}  // namespace ftwire::sim
