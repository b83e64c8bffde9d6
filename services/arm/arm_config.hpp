#pragma once
/// @file Configuration of ftwire-arm (section `ftwire-arm:` of the YAML file). Keys, defaults
/// and units are listed in services/arm/README.md; every key is optional.
#include "ftwire/config/config.hpp"
#include "ftwire/control/config.hpp"
#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::arm {

struct ArmConfig {
  control::ControllerConfig controller;  ///< gain, limits, averaging, ε, budget, workspace, prediction
  double stale_timeout_s = 0.5;          ///< no valid WireState for this long during a task → stop "stale"
  /// While a command executes (sent, not yet settled) and the arm reports its state, valid
  /// WireStates must keep coming: none for this long → hold at once, stop "stale" (0 = only
  /// stale_timeout). One command deadline: the arm must not move blind on dead feedback.
  double feedback_deadline_s = 0.06;
  /// GripperCommand.refresh_timeout: the arm driver halts a motion when neither a refresh nor a
  /// new command arrives within this (a dead controller stops the arm); 0 = no watchdog.
  double command_timeout_s = 0.075;
  double command_refresh_s = 0.02;  ///< re-send period of the executing command (refresh)
  double settle_timeout_s = 10.0;    ///< a command not settled (ArmState) within this → fail "driver"
  double start_timeout_s = 5.0;      ///< no ArmState at all within this after a request → fail "driver"
  double linear_speed = 0.0;         ///< GripperCommand.max_linear_speed, m/s (0 = driver default)
  double angular_speed = 0.0;        ///< GripperCommand.max_angular_speed, rad/s (0 = driver default)
  rod::WireParams wire;              ///< model η until a WireParams sample arrives (latched topic)
  /// Adopt only WireParams flagged converged: an unconverged estimate (few samples, a parameter
  /// at its bound, two updates that disagree) would drive the arm with a wrong model.
  bool require_converged_params = true;
  /// The controller's model: weightless (`model: rod`, line_density_kg_m = 0) or gravity-loaded
  /// (`model: loaded`): ρA (kg/m) and g in the world (m/s²); g in the base wire frame is taken
  /// from ArmState.base_world at the start of each task.
  double line_density_kg_m = 0.0;
  control::Vec3 gravity_world{0.0, 0.0, -9.80665};
  /// Feedback = the averaged wrench fused with the measured pose (section `fusion:`,
  /// control/fusion_config_reader.hpp); `enabled: false`: the averaged wrench alone.
  control::FusionConfig fusion;
};

/// Reads and checks the section; throws config::ConfigError naming the key and the file.
ArmConfig read_arm_config(const config::Config& section);

}  // namespace ftwire::arm
