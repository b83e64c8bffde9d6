#pragma once
/// @file Simulator (and any DDS arm) driver: sends GripperCommand on kGripperCommand, reads
/// ArmState on kArmState. One implementation of control::Driver.
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>

#include <functional>
#include <mutex>
#include <optional>

#include "ftwire/control/driver.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"

namespace ftwire::arm {

class DdsArmDriver : public control::Driver {
 public:
  /// `on_state` is called on the middleware thread for every ArmState; `refresh_timeout` (s) goes
  /// out in every motion command: the arm halts it unless refresh() or a new command follows
  /// within that time (0 = no watchdog).
  DdsArmDriver(const std::shared_ptr<dds::Participant>& participant, double linear_speed,
               double angular_speed, double refresh_timeout,
               std::function<void(const control::DriverState&)> on_state);
  bool send(const control::Pose& target, std::uint64_t command_id) override;
  /// A hold command: the arm stops where it is now (`current`: its last reported pose, sent
  /// for the record; the arm ignores it).
  bool hold(const control::Pose& current, std::uint64_t command_id) override;
  /// Re-sends the last motion command unchanged (same id): the arm's watchdog sees the
  /// controller alive. Nothing after a hold or before the first command.
  bool refresh() override;
  [[nodiscard]] std::optional<control::DriverState> state() const override;

 private:
  double linear_speed_;
  double angular_speed_;
  double refresh_timeout_;
  std::optional<wire_msgs::msg::GripperCommand> last_motion_;  ///< the command refresh() re-sends
  std::function<void(const control::DriverState&)> on_state_;
  mutable std::mutex mutex_;
  std::optional<control::DriverState> state_;
  dds::Publisher<wire_msgs::msg::GripperCommandPubSubType> commands_;
  dds::Subscriber<wire_msgs::msg::ArmStatePubSubType> states_;  // last: its callback uses the above
};

}  // namespace ftwire::arm
