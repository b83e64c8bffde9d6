#pragma once
/// @file Configuration of ftwire-arm (section `ftwire-arm:` of the YAML file). Keys, defaults
/// and units are listed in services/arm/README.md; every key is optional.
#include <string>

#include "ftwire/config/config.hpp"
#include "ftwire/control/config.hpp"
#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::arm {

/// Which arm the controller drives (section `driver:`).
struct DriverConfig {
  /// `ftwire`: GripperCommand out, ArmState in (ftwire-sim, or any arm that speaks ftwire's
  /// types). `pose_stamped`: standard ROS 2 messages only (pose_stamped_driver.hpp).
  std::string type = "ftwire";
  std::string target_topic =
      "rt/arm/second/target_pose";                   ///< geometry_msgs/PoseStamped out (second tool, world)
  std::string base_pose_topic = "rt/arm/base/pose";  ///< geometry_msgs/PoseStamped in (base tool, world)
  std::string second_pose_topic =
      "rt/arm/second/pose";        ///< geometry_msgs/PoseStamped in (second tool, world)
  std::string frame_id = "world";  ///< frame of every pose; measured poses in another frame are refused
  /// Wire frame in the tool frame of each gripper (the pose the robot reports/commands is the
  /// tool's): T_world_wire = T_world_tool · offset. Identity by default.
  geometry::Pose base_wire_in_tool = geometry::Pose::Identity();
  geometry::Pose second_wire_in_tool = geometry::Pose::Identity();
  double position_tolerance_m = 0.001;      ///< reached: within this of the target …
  double orientation_tolerance_rad = 0.01;  ///< … and this, …
  double settle_time_s = 0.05;              ///< … continuously for this long
  double command_timeout_s = 5.0;           ///< not reached within this → the command is refused
  double pose_timeout_s = 0.2;              ///< measured pose older than this → refused (stale)
  double republish_hz = 20.0;  ///< target resent at this rate (watchdogs of streaming controllers)
};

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
  double settle_timeout_s = 10.0;   ///< a command not settled (ArmState) within this → fail "driver"
  /// No ArmState (fail "driver") or no WireState ever (stop "stale") within this after a request.
  double start_timeout_s = 5.0;
  double linear_speed = 0.0;   ///< GripperCommand.max_linear_speed, m/s (0 = driver default)
  double angular_speed = 0.0;  ///< GripperCommand.max_angular_speed, rad/s (0 = driver default)
  rod::WireParams wire;        ///< model η until a WireParams sample arrives (latched topic)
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
  DriverConfig driver;
};

/// Reads and checks the `driver:` section; throws config::ConfigError naming the key and the file.
DriverConfig read_driver_config(const config::Config& section);

/// Reads and checks the section; throws config::ConfigError naming the key and the file.
ArmConfig read_arm_config(const config::Config& section);

}  // namespace ftwire::arm
