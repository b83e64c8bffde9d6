#include "ftwire/control/pose_command_monitor.hpp"

#include <Eigen/Geometry>
#include <cstdio>

namespace ftwire::control {
namespace {
double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }
}  // namespace

void PoseCommandMonitor::measured(const Pose& b, std::int64_t t_ns,
                                  const std::optional<geometry::Mat3>& base_R_world) {
  b_ = b;
  base_R_world_ = base_R_world;
  measured_ns_ = t_ns;
  if (phase_ != Phase::kMoving) return;
  const double dp = (b.translation() - target_.translation()).norm();
  const double da = Eigen::AngleAxisd(b.linear().transpose() * target_.linear()).angle();
  if (dp <= rules_.position_tolerance_m && da <= rules_.orientation_tolerance_rad) {
    if (!within_since_ns_) within_since_ns_ = t_ns;
    if (seconds(t_ns - *within_since_ns_) >= rules_.settle_time_s) phase_ = Phase::kReached;
  } else {
    within_since_ns_.reset();
  }
}

void PoseCommandMonitor::commanded(const Pose& target, std::uint64_t id, std::int64_t now_ns) {
  target_ = target;
  id_ = id;
  sent_ns_ = now_ns;
  within_since_ns_.reset();
  refusal_.clear();
  phase_ = Phase::kMoving;
  if (rules_.settle_time_s <= 0.0 && b_) measured(*b_, measured_ns_, base_R_world_);  // already there
}

std::optional<DriverState> PoseCommandMonitor::state(std::int64_t now_ns) {
  if (!b_) return std::nullopt;
  char buf[160];
  const double age = seconds(now_ns - measured_ns_);
  if (phase_ == Phase::kMoving && age > rules_.pose_timeout_s) {
    std::snprintf(buf, sizeof buf, "refused: no measured pose for %.2f s (pose_timeout %.2f s)", age,
                  rules_.pose_timeout_s);
    refusal_ = buf;
    phase_ = Phase::kRefused;
  }
  if (phase_ == Phase::kMoving && seconds(now_ns - sent_ns_) > rules_.command_timeout_s) {
    const double dp = (b_->translation() - target_.translation()).norm();
    const double da = Eigen::AngleAxisd(b_->linear().transpose() * target_.linear()).angle();
    std::snprintf(buf, sizeof buf, "refused: target not reached within %.2f s (off by %.1f mm, %.3f rad)",
                  rules_.command_timeout_s, dp * 1e3, da);
    refusal_ = buf;
    phase_ = Phase::kRefused;
  }
  DriverState s;
  s.b = *b_;
  s.base_R_world = base_R_world_;
  s.last_command_id = id_;
  s.moving = phase_ == Phase::kMoving;
  s.status = phase_ == Phase::kRefused ? refusal_ : "ok";
  if ((phase_ == Phase::kIdle || phase_ == Phase::kReached) && age > rules_.pose_timeout_s) {
    std::snprintf(buf, sizeof buf, "stale: no measured pose for %.2f s", age);
    s.status = buf;  // idle: reported, nothing to refuse
  }
  return s;
}

}  // namespace ftwire::control
