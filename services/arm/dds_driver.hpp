#pragma once
/// @file Simulator (and any DDS arm) driver: sends GripperCommand on kGripperCommand, reads
/// ArmState on kArmState. One implementation of control::Driver.
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>

#include <functional>
#include <mutex>

#include "ftwire/control/driver.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"

namespace ftwire::arm {

class DdsArmDriver : public control::Driver {
 public:
  /// `on_state` is called on the middleware thread for every ArmState.
  DdsArmDriver(const std::shared_ptr<dds::Participant>& participant, double linear_speed,
               double angular_speed, std::function<void(const control::DriverState&)> on_state);
  bool send(const control::Pose& target, std::uint64_t command_id) override;
  [[nodiscard]] std::optional<control::DriverState> state() const override;

 private:
  double linear_speed_;
  double angular_speed_;
  std::function<void(const control::DriverState&)> on_state_;
  mutable std::mutex mutex_;
  std::optional<control::DriverState> state_;
  dds::Publisher<wire_msgs::msg::GripperCommandPubSubType> commands_;
  dds::Subscriber<wire_msgs::msg::ArmStatePubSubType> states_;  // last: its callback uses the above
};

}  // namespace ftwire::arm
