#pragma once
/// @file A real arm behind ftwire-arm with standard ROS 2 messages only (`driver: {type:
/// pose_stamped}`): the second gripper's target pose goes out as geometry_msgs/PoseStamped in
/// the world frame (for a Cartesian pose controller), both grippers' measured poses come in as
/// geometry_msgs/PoseStamped. The pose frames are the tools'; the wire frames are fixed offsets
/// in them. Whether the arm has reached a command, is moving, or failed it (not reached within
/// command_timeout, no measured pose for pose_timeout) is control::PoseCommandMonitor's rule, so
/// ftwire-arm's safety stops apply unchanged. No target (nor hold) is computed from measured
/// poses older than pose_timeout: send() refuses it and the command fails at once. The target is
/// resent at republish_hz (watchdogs of streaming controllers); a state report goes to
/// `on_state` every 10 ms.
#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "arm_config.hpp"
#include "ftwire/control/driver.hpp"
#include "ftwire/control/pose_command_monitor.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"

namespace ftwire::arm {

class PoseStampedArmDriver : public control::Driver {
 public:
  using OnState = std::function<void(const control::DriverState&)>;
  PoseStampedArmDriver(const std::shared_ptr<dds::Participant>& participant, DriverConfig cfg,
                       OnState on_state);
  ~PoseStampedArmDriver() override;
  PoseStampedArmDriver(const PoseStampedArmDriver&) = delete;
  PoseStampedArmDriver& operator=(const PoseStampedArmDriver&) = delete;

  bool send(const control::Pose& target, std::uint64_t command_id) override;
  [[nodiscard]] std::optional<control::DriverState> state() const override;

 private:
  void on_pose(bool base, const geometry_msgs::msg::PoseStamped& m);
  void run();
  bool publish_target_locked();

  DriverConfig cfg_;
  OnState on_state_;
  mutable std::mutex mutex_;
  control::PoseCommandMonitor monitor_;
  std::optional<control::Pose> base_wire_world_;  ///< latest measured base wire frame in the world
  std::int64_t base_ns_ = 0;
  std::int64_t measured_ns_ = 0;                    ///< freshness of the latest b (its older part), steady ns
  std::optional<control::Pose> target_tool_world_;  ///< latest target of the second tool in the world
  std::optional<control::DriverState> state_;
  std::int64_t last_publish_ns_ = 0;
  long refused_samples_ = 0;
  std::atomic<bool> quit_{false};
  dds::Publisher<geometry_msgs::msg::PoseStampedPubSubType> target_;
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::PoseStampedPubSubType>> base_sub_;
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::PoseStampedPubSubType>> second_sub_;
  std::thread thread_;
};

}  // namespace ftwire::arm
