#pragma once
/// @file The services' configuration file (ftwire.yaml) that `ftwire demo` and the experiments
/// write: every service on one private DDS domain, the simulated world with gravity, a calibrated
/// sensor (or the raw one), the arm's positioning noise, and per-service sections.
#include <cstdint>
#include <string>
#include <vector>

#include "ftwire/sim/wire.hpp"

namespace ftwire::cli::system {

/// The demo's five services; an experiment may add ftwire-plan or leave ftwire-identify out.
std::vector<std::string> default_services();

struct SystemConfig {
  std::string preset = "nitinol-3mm-820";  ///< wire preset of the simulated world
  std::uint64_t seed = 1;                  ///< the world's seed (noise streams, spikes)
  std::string sim_mode = "realtime";       ///< ftwire-sim `mode`
  double sim_speed = 1.0;                  ///< realtime: simulated seconds per wall second
  /// Start pose of the second gripper, YAML of the world's `initial_b` ({position, rpy} or a
  /// 4×4 matrix); empty = the world's default.
  std::string initial_b;
  bool raw_sensor = false;              ///< keep the sensor's cross-talk and non-linearity
  double arm_position_noise = 0.0;      ///< m per world axis per command (reference: 0.010)
  double arm_rotation_noise_deg = 0.0;  ///< degrees per world axis per command (reference: 3)
  /// The simulator's arm noise model (sim::ArmNoiseModel): `per_command` (a fresh draw for every
  /// command) or `pose_field` (a repeatable, smooth function of the commanded pose, like a real
  /// arm's calibration error; correlation 0.1 m / 30°).
  std::string arm_noise_model = "per_command";
  double arm_max_linear_speed = 0.15;  ///< m/s, the simulated arm's speed limit
  double arm_max_angular_speed = 1.0;  ///< rad/s
  double truth_rate_hz = 50.0;         ///< ftwire-sim's ArmState and truth rate, Hz
  /// ftwire-shape's collision detector (unexplained wrench jumps → COLLISION events, which stop
  /// ftwire-arm). The experiments switch it off: the simulator reports true contacts itself, and
  /// the arm noise's 10 mm jumps trip the detector (measured: false stops in both experiments).
  bool shape_collision_detector = true;
  std::string identify_cost = "absolute";
  /// Gravity-aware models: ftwire-identify fits the loaded rod (line density from the wire,
  /// gravity from the base gripper's orientation) with noise-weighted residuals, and ftwire-shape
  /// uses the loaded backend. Measured (identification_study): ≤ 2.4 % on the four Nitinol
  /// presets after 10 samples, against 3–16 % for the gravity-free absolute cost.
  bool gravity_models = true;
  /// With gravity_models: ftwire-arm's controller uses the gravity-loaded model too (J(ã), the
  /// open loop's poses and the stability check; `model: loaded` with the wire's line density).
  /// The weightless J maps a step in A to a twist that is off by about the step itself on the
  /// 3 mm wire (control_forward_model_test), which the feedback then has to correct.
  bool arm_loaded_model = true;
  bool identify_round = false;
  /// `ftwire-arm:` section as a YAML flow mapping.
  std::string arm_section = "{samples: 10, tolerance: 0.05}";
  /// Pose–wrench fusion in ftwire-shape and ftwire-arm (control/fused_feedback.hpp): σ of the
  /// measured gripper pose they assume. The simulated arm reports its pose exactly; what is left
  /// is the identified model's error (L within ≈ 0.2 %, ≈ 1.5 mm at the tip).
  bool fusion = true;
  double pose_std_m = 0.001;
  double pose_std_rad = 0.005;
  /// `ftwire-plan:` section as a YAML flow mapping (used when ftwire-plan is a service).
  std::string plan_section = "{}";
  std::vector<std::string> services = default_services();
  /// deploy/security/make-pki.sh folder: every service runs with DDS Security and its own
  /// identity (`dds.security.dir`); empty = security off.
  std::string security_dir;
};

/// `{position: [x, y, z], rpy: [r, p, y]}` (m, rad) for SystemConfig::initial_b.
std::string pose_yaml(const std::vector<double>& xyz_rpy);
/// A 4×4 row-major matrix literal for SystemConfig::initial_b.
std::string pose_yaml(const geometry::Pose& b);

/// The file's text for `domain`; identification state goes to dir/identify-state.json.
/// @throws std::invalid_argument for an unknown preset.
std::string config_yaml(const SystemConfig& c, const sim::Wire& wire, int domain, const std::string& dir);

}  // namespace ftwire::cli::system
