#pragma once
/// @file The simulated world: a gravity-loaded wire held by two grippers, an F/T sensor at the
/// base, motion capture, a noisy speed-limited second arm, obstacles. Algorithm only; the DDS
/// process `ftwire-sim` wraps it.
///
/// ## Use (service author)
/// ```cpp
/// World world(config);                       // throws std::invalid_argument (one line) if bad
/// world.command(b_target);                   // GripperCommand → accepted or refused (+ event)
/// world.set_scene(scene);                    // Scene topic (poses in the base wire frame)
/// world.step(0.01);                          // advance 10 ms of simulated time
/// for (auto& s : world.take_wrench_samples()) publish(s);   // rt/wire/ft, sensor frame
/// for (auto& m : world.take_marker_frames()) publish(m);    // markers, world frame
/// publish(world.arm_state()); publish(world.ground_truth()); // truth topic
/// for (auto& e : world.take_events()) publish(e);
/// ```
/// Real-time mode: call step(wall-clock dt) from a timer. Lockstep mode: call step(dt) with a
/// fixed dt as fast as the CPU allows; every output is a function of (config, seed, the sequence
/// of calls) only — no wall clock, no global state — so runs are reproducible.
///
/// ## One step
/// 1. the arm advances toward its noisy goal (bounded speed);
/// 2. the equilibrium is continued quasi-statically from the current one to the new tip pose
///    (continuation.hpp): snaps become `snap` events, no stable solution → `solver_failure`
///    and the arm is stopped;
/// 3. the new shape is checked against the scene (common/collision, capsule chain of the wire's
///    `truth_points` points): on contact the wire and the arm are held at the last collision-free
///    equilibrium, a `collision` event is emitted (at onset) and a contact disturbance is added to
///    the base wrench: the obstacle pushes the wire with F = min(max_force, preload + stiffness·d)
///    along the contact normal at the contact point, d the penetration the blocked motion
///    attempted; the base gripper carries the share (1 − s_c/L) of it (s_c the contact's arc
///    length), i.e. the wire exerts (p_c × F', F') on the base, F' = (1 − s_c/L)·F;
/// 4. sensor samples and mocap frames due in (t, t + dt] are produced from the wrench and shape
///    interpolated linearly over the step (no interpolation across a snap).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sim/arm.hpp"
#include "ftwire/sim/continuation.hpp"
#include "ftwire/sim/events.hpp"
#include "ftwire/sim/ft_sensor.hpp"
#include "ftwire/sim/mocap.hpp"
#include "ftwire/sim/wire.hpp"

#if FTWIRE_SIM_HAVE_COLLISION
#include "ftwire/collision/scene.hpp"
#endif

namespace ftwire::sim {

struct ContactConfig {
  double preload = 0.05;     ///< force at first touch, N
  double stiffness = 200.0;  ///< per m of attempted penetration, N/m
  double max_force = 2.0;    ///< cap, N
  double margin = 0.0;       ///< collision margin added to the wire radius, m
};

struct WorldConfig {
  std::string preset = "nitinol-2mm-820";     ///< name used when `wire` was not given explicitly
  Wire wire;                                  ///< resolved wire (from_preset() fills it)
  Vec3 gravity{0.0, 0.0, -kStandardGravity};  ///< world frame, m/s²
  /// Pose of the base wire frame in the world (base gripper fixed). Default: 1 m above the
  /// world origin, wire leaving horizontally along world x.
  Pose base_in_world = default_base();
  /// Initial tip pose b (base wire frame). Default: p = (0.6, 0.1, 0)·L, R = Rz(−0.6 rad): a
  /// horizontal arc that sags (not symmetric about the base axis, so the solution is unique).
  std::optional<Pose> initial_b;
  /// Optional initial base wrench (base wire frame); if given, b = q(L; a) and no solve is needed.
  std::optional<Vec6> initial_a;
  int rod_steps = 0;      ///< steps of every rod model integration, 0 = the model's rule (rod/stability.hpp)
  int truth_points = 41;  ///< shape points in the ground truth and for collision checks
  ContinuationOptions continuation{};
  FtSensorConfig sensor{};
  MocapConfig mocap{};
  ArmConfig arm{};
  ContactConfig contact{};
  std::uint64_t seed = 1;  ///< every random stream derives from it

  static Pose default_base();
  /// Config for a preset name (throws std::invalid_argument if unknown).
  static WorldConfig from_preset(const std::string& name);
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Truth topic content: never for estimators in normal operation.
struct GroundTruth {
  std::int64_t stamp_ns = 0;
  Vec6 a = Vec6::Zero();  ///< total wrench on the base gripper (equilibrium + contact), base wire frame
  Vec6 a_equilibrium = Vec6::Zero();   ///< equilibrium wrench of the rod model
  Vec6 contact_wrench = Vec6::Zero();  ///< contact disturbance part of a
  Pose b = Pose::Identity();           ///< true tip pose (second gripper's wire frame) in the base wire frame
  Pose base_in_world = Pose::Identity();
  std::vector<Vec3> points;  ///< centreline, base wire frame, t_k = k·L/(m−1)
  bool stable = true;
  bool in_contact = false;
  double energy = 0.0;  ///< J
  int snaps = 0;        ///< snaps so far
};

class World {
 public:
  /// Validates the config and finds the initial equilibrium; throws std::invalid_argument with
  /// one line on a bad config or when no stable initial equilibrium exists.
  explicit World(const WorldConfig& config);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// New gripper goal (second gripper's wire frame in the base wire frame). Refusals and
  /// acceptances are also queued as events.
  CommandResult command(const Pose& b_target);
  /// Stops the second gripper where it is now (Arm::halt): a hold command, or the arm driver's
  /// command timeout. The wire stays at its current equilibrium.
  void hold();
#if FTWIRE_SIM_HAVE_COLLISION
  /// Replaces the obstacles (poses in the base wire frame). Throws std::invalid_argument if invalid.
  void set_scene(const collision::Scene& scene);
#endif
  /// Advances simulated time by dt > 0 seconds.
  void step(double dt);

  /// Samples produced since the last call (sensor frame, torque first).
  std::vector<WrenchSample> take_wrench_samples();
  /// Mocap frames produced since the last call (world frame).
  std::vector<MarkerFrame> take_marker_frames();
  /// Events since the last call.
  std::vector<Event> take_events();

  [[nodiscard]] ArmState arm_state() const;
  [[nodiscard]] GroundTruth ground_truth() const;
  [[nodiscard]] std::int64_t time_ns() const;
  [[nodiscard]] const WorldConfig& config() const;
  /// Gravity in the base wire frame, m/s².
  [[nodiscard]] Vec3 gravity_base() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftwire::sim
