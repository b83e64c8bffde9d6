#pragma once
/// @file The second arm: executes gripper commands with positioning noise and bounded speed.
///
/// Poses are those of the second gripper's wire frame in the base wire frame (b); the workspace
/// box is in the world frame (via the base wire frame's world pose). A command is checked first
/// (finite, rigid, origin inside the workspace box, distance from the base ≤ max_reach·L) and
/// refused with a reason otherwise. An accepted command gets one draw of positioning noise: the
/// goal is the target displaced by N(0, σ_p²) per world axis and rotated by exp(N(0, σ_r²) per
/// world axis) (the reference experiments' repeatability, σ_p = 10 mm, σ_r = 3°; zero for
/// open-loop baselines); the goal is then clamped into the workspace and reach. The gripper
/// moves along a straight line and a slerp with one common progress, at the largest speed that
/// keeps |v| ≤ max_linear_speed and |ω| ≤ max_angular_speed.
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/sim/rng.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

struct ArmConfig {
  double max_linear_speed = 0.05;                   ///< m/s
  double max_angular_speed = 0.5;                   ///< rad/s
  double position_noise_std = 0.010;                ///< per world axis, m, per command
  double rotation_noise_std = 0.05235987755982988;  ///< per world axis, rad (3°), per command
  Vec3 workspace_min{-0.5, -1.0, 0.0};  ///< world frame box for the gripper's wire-frame origin, m
  Vec3 workspace_max{2.0, 1.0, 2.0};
  double max_reach = 0.98;  ///< ‖b.translation‖ ≤ max_reach·L (inextensible wire)

  [[nodiscard]] std::optional<std::string> validate() const;
};

struct CommandResult {
  bool accepted = false;
  std::string reason;            ///< why refused
  Pose goal = Pose::Identity();  ///< noisy goal actually driven to (base wire frame)
};

struct ArmState {
  Pose b = Pose::Identity();       ///< current pose of the second gripper's wire frame (base frame)
  Pose target = Pose::Identity();  ///< last accepted commanded pose (base frame)
  Pose goal = Pose::Identity();    ///< noisy goal being driven to (base frame)
  bool moving = false;
  bool blocked = false;  ///< stopped by a collision or a solver failure
  std::string blocked_reason;
};

class Arm {
 public:
  /// `b0`: initial pose; `base_in_world`: base wire frame in the world; `L`: wire length, m.
  Arm(const ArmConfig& config, const Pose& b0, const Pose& base_in_world, double L, std::uint64_t seed);

  /// Checks and accepts or refuses a commanded pose (base wire frame).
  CommandResult command(const Pose& b_target);
  /// Advances the motion by dt seconds; returns the new pose.
  Pose advance(double dt);
  /// Stops and holds at `b` (collision / solver failure) until the next command.
  void block(const Pose& b, const std::string& reason);
  /// Reason a target would be refused, nothing if acceptable.
  [[nodiscard]] std::optional<std::string> check(const Pose& b_target) const;
  [[nodiscard]] const ArmState& state() const { return state_; }
  [[nodiscard]] const ArmConfig& config() const { return config_; }

 private:
  ArmConfig config_;
  Pose base_in_world_;
  double L_;
  Rng rng_;
  ArmState state_;
  Pose start_ = Pose::Identity();
  double progress_ = 1.0;
  double duration_ = 0.0;
};

}  // namespace ftwire::sim
