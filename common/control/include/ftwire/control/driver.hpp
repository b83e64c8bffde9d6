#pragma once
/// @file The arm driver interface: what the controller needs from an arm. The service's DDS
/// driver (GripperCommand → ftwire-sim, ArmState back) is one implementation, PlantDriver (an
/// in-process Plant) another; a real arm driver is one more.
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/control/plant.hpp"

namespace ftwire::control {

struct DriverState {
  Pose b = Pose::Identity();          ///< second gripper's wire frame in the base wire frame (m)
  bool moving = false;                ///< the arm is executing a command
  std::uint64_t last_command_id = 0;  ///< id of the last command the arm accepted
  std::string status = "ok";          ///< "ok" or why the last command was refused
  /// Orientation of the base gripper's wire frame in the world, if the arm reports it (the
  /// gravity-loaded model needs g in the base wire frame: R_world_baseᵀ·g_world).
  std::optional<geometry::Mat3> base_R_world;
};

class Driver {
 public:
  virtual ~Driver() = default;
  /// Sends target pose b (base wire frame) under `command_id`; false if it could not be sent.
  virtual bool send(const Pose& target, std::uint64_t command_id) = 0;
  /// The latest arm state, or nothing before the first report.
  [[nodiscard]] virtual std::optional<DriverState> state() const = 0;
  /// Stops the arm where it is under `command_id` (`current`: its last reported pose b, base wire
  /// frame). Default: a motion command to `current`, for arms without a stop command.
  virtual bool hold(const Pose& current, std::uint64_t command_id) { return send(current, command_id); }
  /// Re-sends the executing command so that an arm-side watchdog sees the controller alive.
  /// Default: nothing to refresh (true).
  virtual bool refresh() { return true; }
};

/// Driver over an in-process Plant: send() executes at once (moving is never true).
class PlantDriver : public Driver {
 public:
  explicit PlantDriver(Plant& plant) : plant_(plant) {}
  bool send(const Pose& target, std::uint64_t command_id) override;
  [[nodiscard]] std::optional<DriverState> state() const override;
  /// The plant's verdict on the last command.
  [[nodiscard]] const PlantMove& last_move() const { return last_; }

 private:
  Plant& plant_;
  std::uint64_t last_id_ = 0;
  PlantMove last_{true, false, {}};
};

}  // namespace ftwire::control
