#pragma once
/// @file Turns a pose-commanded arm (one that takes a target pose and reports its measured pose,
/// nothing else: a ROS 2 Cartesian pose controller) into the Driver's state: has the arm reached
/// the last command, is it still on its way, or has the command failed (not reached within its
/// timeout, or no measured pose for too long). The controller's own safety stops act on that
/// state exactly as on the simulator's ArmState (a refused command ends the task, FAILED driver).
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/control/driver.hpp"

namespace ftwire::control {

struct PoseCommandRules {
  double position_tolerance_m = 0.001;      ///< reached: ‖p − p_target‖ ≤ this …
  double orientation_tolerance_rad = 0.01;  ///< … and the angle to the target ≤ this …
  double settle_time_s = 0.05;              ///< … continuously for this long (s)
  double command_timeout_s = 5.0;           ///< not reached this long after the command → refused
  double pose_timeout_s = 0.2;              ///< newest measured pose older than this → refused
};

class PoseCommandMonitor {
 public:
  explicit PoseCommandMonitor(PoseCommandRules rules) : rules_(rules) {}

  /// A measured pose b (second gripper's wire frame in the base wire frame, m) taken at `t_ns`
  /// (monotonic clock, ns); `base_R_world` as DriverState::base_R_world.
  void measured(const Pose& b, std::int64_t t_ns, const std::optional<geometry::Mat3>& base_R_world = {});
  /// Command `id` with target b sent at `now_ns`.
  void commanded(const Pose& target, std::uint64_t id, std::int64_t now_ns);
  /// The state at `now_ns`: nothing before the first measured pose. While a command is on its
  /// way: moving, last_command_id = its id. Reached (latched): not moving, status "ok". Failed
  /// (latched): not moving, status "refused: …" with the reason.
  [[nodiscard]] std::optional<DriverState> state(std::int64_t now_ns);
  [[nodiscard]] const PoseCommandRules& rules() const { return rules_; }

 private:
  enum class Phase { kIdle, kMoving, kReached, kRefused };
  PoseCommandRules rules_;
  std::optional<Pose> b_;
  std::optional<geometry::Mat3> base_R_world_;
  std::int64_t measured_ns_ = 0;
  Phase phase_ = Phase::kIdle;
  Pose target_ = Pose::Identity();
  std::uint64_t id_ = 0;
  std::int64_t sent_ns_ = 0;
  std::optional<std::int64_t> within_since_ns_;  ///< first measurement of the current run within tolerance
  std::string refusal_;
};

}  // namespace ftwire::control
