#include "pose_stamped_driver.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"

namespace ftwire::arm {
namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

control::PoseCommandRules rules(const DriverConfig& c) {
  control::PoseCommandRules r;
  r.position_tolerance_m = c.position_tolerance_m;
  r.orientation_tolerance_rad = c.orientation_tolerance_rad;
  r.settle_time_s = c.settle_time_s;
  r.command_timeout_s = c.command_timeout_s;
  r.pose_timeout_s = c.pose_timeout_s;
  return r;
}

/// A usable measured pose: finite, unit quaternion.
bool usable(const geometry_msgs::msg::Pose& p) {
  const auto& q = p.orientation();
  const double n = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  return std::isfinite(p.position().x()) && std::isfinite(p.position().y()) &&
         std::isfinite(p.position().z()) && std::isfinite(n) && std::abs(n - 1.0) < 1e-3;
}

}  // namespace

PoseStampedArmDriver::PoseStampedArmDriver(const std::shared_ptr<dds::Participant>& participant,
                                           DriverConfig cfg, OnState on_state)
    : cfg_(std::move(cfg)),
      on_state_(std::move(on_state)),
      monitor_(rules(cfg_)),
      target_(participant, cfg_.target_topic, dds::Role::kCommand) {
  auto sub = [&](bool base, const std::string& topic) {
    return std::make_unique<dds::Subscriber<geometry_msgs::msg::PoseStampedPubSubType>>(
        participant, topic, dds::Role::kSensorStream,
        [this, base](const geometry_msgs::msg::PoseStamped& m, const dds::SampleMeta&) { on_pose(base, m); });
  };
  base_sub_ = sub(true, cfg_.base_pose_topic);
  second_sub_ = sub(false, cfg_.second_pose_topic);
  thread_ = std::thread([this] { run(); });
  spdlog::info(
      "ftwire-arm: pose_stamped driver: target {} , measured {} and {} (frame '{}'), command timeout {} s",
      cfg_.target_topic, cfg_.base_pose_topic, cfg_.second_pose_topic, cfg_.frame_id, cfg_.command_timeout_s);
}

PoseStampedArmDriver::~PoseStampedArmDriver() {
  base_sub_.reset();
  second_sub_.reset();
  quit_ = true;
  if (thread_.joinable()) thread_.join();
}

void PoseStampedArmDriver::on_pose(bool base, const geometry_msgs::msg::PoseStamped& m) {
  std::lock_guard lock(mutex_);
  if (m.header().frame_id() != cfg_.frame_id || !usable(m.pose())) {
    if (refused_samples_++ % 1000 == 0)
      spdlog::warn(
          "ftwire-arm: ignoring a measured pose on {} (frame '{}', expected '{}', or not a unit quaternion)",
          base ? cfg_.base_pose_topic : cfg_.second_pose_topic, m.header().frame_id(), cfg_.frame_id);
    return;
  }
  const std::int64_t now = steady_ns();
  if (base) {
    base_wire_world_ = dds::from_msg(m.pose()) * cfg_.base_wire_in_tool;
    base_ns_ = now;
    return;
  }
  if (!base_wire_world_) return;
  const control::Pose second_wire_world = dds::from_msg(m.pose()) * cfg_.second_wire_in_tool;
  // Freshness of b is that of its older part: a silent base stream makes b stale too.
  measured_ns_ = std::min(now, base_ns_);
  monitor_.measured(base_wire_world_->inverse() * second_wire_world, measured_ns_,
                    base_wire_world_->linear());
}

bool PoseStampedArmDriver::send(const control::Pose& target, std::uint64_t command_id) {
  std::lock_guard lock(mutex_);
  if (!base_wire_world_) return false;  // no frame to express the target in yet
  const std::int64_t now = steady_ns();
  monitor_.commanded(target, command_id, now);
  state_ = monitor_.state(now);  // refused at once if the measured poses are stale
  const double age_s = static_cast<double>(now - measured_ns_) * 1e-9;
  if (age_s > cfg_.pose_timeout_s) {
    // The base frame and b are where the arm was, not where it is: no target from them (a hold
    // included). The arm keeps the last target sent on fresh poses; the task fails "driver".
    spdlog::warn("ftwire-arm: target {} not sent: no measured pose for {:.2f} s (pose_timeout {} s)",
                 command_id, age_s, cfg_.pose_timeout_s);
    return false;
  }
  target_tool_world_ = *base_wire_world_ * target * cfg_.second_wire_in_tool.inverse();
  return publish_target_locked();
}

bool PoseStampedArmDriver::publish_target_locked() {
  geometry_msgs::msg::PoseStamped m;
  m.header().stamp(dds::to_msg_time(dds::now_ns()));
  m.header().frame_id(cfg_.frame_id);
  m.pose(dds::to_msg(*target_tool_world_));
  last_publish_ns_ = steady_ns();
  return target_.publish(m);
}

std::optional<control::DriverState> PoseStampedArmDriver::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void PoseStampedArmDriver::run() {
  const auto period = std::chrono::milliseconds(10);
  auto next = std::chrono::steady_clock::now();
  while (!quit_) {
    next += period;
    std::this_thread::sleep_until(next);
    std::optional<control::DriverState> s;
    {
      std::lock_guard lock(mutex_);
      const std::int64_t now = steady_ns();
      state_ = monitor_.state(now);
      s = state_;
      if (target_tool_world_ && cfg_.republish_hz > 0.0 &&
          static_cast<double>(now - last_publish_ns_) >= 1e9 / cfg_.republish_hz)
        publish_target_locked();
    }
    if (s && on_state_) on_state_(*s);
  }
}

}  // namespace ftwire::arm
