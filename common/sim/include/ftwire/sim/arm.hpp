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
///
/// Two noise models (ArmNoiseModel): `per_command`, a fresh draw for every command (the
/// default; feedback cannot beat one draw, since every correction brings a new one), and
/// `pose_field`, the positioning error as a smooth function of the commanded pose — what the
/// kinematic calibration error of a real arm (or of the two arms' relative pose) looks like: the
/// same pose always gets the same error, a nearby pose a nearly equal one. Each of the six error
/// components is a stationary Gaussian random field over x = (p / ℓ_p, log R / ℓ_r) of the target
/// b (base wire frame) with the given σ and a squared-exponential correlation of unit length in x,
/// realised by random Fourier features (64 per component, drawn from the seed): e(x) =
/// σ·√(2/K)·Σ_k cos(ω_k·x + φ_k), ω_k ~ N(0, I₆), φ_k ~ U(0, 2π).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "ftwire/sim/rng.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

enum class ArmNoiseModel {
  kPerCommand,  ///< independent N(0, σ²) draw for every accepted command
  kPoseField,   ///< smooth random field of the commanded pose (see the file comment)
};

struct ArmConfig {
  double max_linear_speed = 0.05;                   ///< m/s
  double max_angular_speed = 0.5;                   ///< rad/s
  double position_noise_std = 0.010;                ///< per world axis, m, per command
  double rotation_noise_std = 0.05235987755982988;  ///< per world axis, rad (3°), per command
  ArmNoiseModel noise_model = ArmNoiseModel::kPerCommand;
  double noise_correlation_m = 0.1;     ///< pose_field: correlation length ℓ_p in position, m
  double noise_correlation_rad = 0.5;   ///< pose_field: correlation length ℓ_r in rotation, rad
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
  /// Stops where the gripper is now (a hold command or a command timeout): the current pose
  /// becomes target and goal; no positioning error is drawn. Not a block: the next command moves.
  void halt();
  /// Reason a target would be refused, nothing if acceptable.
  [[nodiscard]] std::optional<std::string> check(const Pose& b_target) const;
  [[nodiscard]] const ArmState& state() const { return state_; }
  [[nodiscard]] const ArmConfig& config() const { return config_; }
  /// Positioning error (dp world m, dr world rad) the pose_field model gives target b.
  [[nodiscard]] std::pair<Vec3, Vec3> field_error(const Pose& b_target) const;

 private:
  ArmConfig config_;
  Pose base_in_world_;
  double L_;
  Rng rng_;
  /// pose_field: per error component (dp x y z, dr x y z) K frequency rows ω_k and phases φ_k.
  std::array<Eigen::Matrix<double, Eigen::Dynamic, 6>, 6> field_omega_;
  std::array<Eigen::VectorXd, 6> field_phase_;
  ArmState state_;
  Pose start_ = Pose::Identity();
  double progress_ = 1.0;
  double duration_ = 0.0;
};

}  // namespace ftwire::sim
