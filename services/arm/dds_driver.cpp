#include "dds_driver.hpp"

#include <cmath>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"

namespace ftwire::arm {

DdsArmDriver::DdsArmDriver(const std::shared_ptr<dds::Participant>& participant, double linear_speed,
                           double angular_speed, double refresh_timeout,
                           std::function<void(const control::DriverState&)> on_state)
    : linear_speed_(linear_speed),
      angular_speed_(angular_speed),
      refresh_timeout_(refresh_timeout),
      on_state_(std::move(on_state)),
      commands_(participant, dds::topics::kGripperCommand, dds::Role::kCommand),
      states_(participant, dds::topics::kArmState, dds::Role::kSensorStream,
              [this](const wire_msgs::msg::ArmState& m, const dds::SampleMeta&) {
                control::DriverState s;
                s.b = dds::from_msg(m.b());
                s.moving = m.moving();
                s.last_command_id = m.last_command_id();
                s.status = m.status();
                const auto& q = m.base_world().orientation();
                const double qn = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
                if (std::isfinite(qn) && std::abs(qn - 1.0) < 1e-3)
                  s.base_R_world = dds::from_msg(m.base_world()).linear();
                {
                  std::lock_guard lock(mutex_);
                  state_ = s;
                }
                if (on_state_) on_state_(s);
              }) {}

bool DdsArmDriver::send(const control::Pose& target, std::uint64_t command_id) {
  wire_msgs::msg::GripperCommand cmd;
  cmd.header().stamp(dds::to_msg_time(dds::now_ns()));
  cmd.header().frame_id("base_wire");
  cmd.request_id(command_id);
  cmd.target(dds::to_msg(target));
  cmd.max_linear_speed(linear_speed_);
  cmd.max_angular_speed(angular_speed_);
  cmd.refresh_timeout(refresh_timeout_);
  last_motion_ = cmd;
  return commands_.publish(cmd);
}

bool DdsArmDriver::hold(const control::Pose& current, std::uint64_t command_id) {
  wire_msgs::msg::GripperCommand cmd;
  cmd.header().stamp(dds::to_msg_time(dds::now_ns()));
  cmd.header().frame_id("base_wire");
  cmd.request_id(command_id);
  cmd.target(dds::to_msg(current));
  cmd.hold(true);
  last_motion_.reset();
  return commands_.publish(cmd);
}

bool DdsArmDriver::refresh() {
  if (!last_motion_) return false;
  return commands_.publish(*last_motion_);
}

std::optional<control::DriverState> DdsArmDriver::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

}  // namespace ftwire::arm
