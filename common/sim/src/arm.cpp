#include "ftwire/sim/arm.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <tuple>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sim {

std::optional<std::string> ArmConfig::validate() const {
  if (!(max_linear_speed > 0.0) || !(max_angular_speed > 0.0))
    return std::string("arm: max_linear_speed and max_angular_speed must be > 0");
  if (!(position_noise_std >= 0.0) || !(rotation_noise_std >= 0.0))
    return std::string("arm: position_noise_std and rotation_noise_std must be >= 0");
  if (!workspace_min.allFinite() || !workspace_max.allFinite() ||
      (workspace_min.array() >= workspace_max.array()).any())
    return std::string("arm: workspace_min must be below workspace_max on every axis");
  if (!(max_reach > 0.0 && max_reach <= 1.0)) return std::string("arm: max_reach must be in (0, 1]");
  if (!(noise_correlation_m > 0.0) || !(noise_correlation_rad > 0.0) || !std::isfinite(noise_correlation_m) ||
      !std::isfinite(noise_correlation_rad))
    return std::string("arm: noise_correlation_m and noise_correlation_rad must be finite and > 0");
  return std::nullopt;
}

Arm::Arm(const ArmConfig& config, const Pose& b0, const Pose& base_in_world, double L, std::uint64_t seed)
    : config_(config), base_in_world_(base_in_world), L_(L), rng_(seed, 0xa23ULL) {
  state_.b = state_.target = state_.goal = start_ = b0;
  if (config_.noise_model == ArmNoiseModel::kPoseField) {
    constexpr int kFeatures = 64;
    Rng field_rng(seed, 0xf1e1dULL);  // own stream: the per-command stream stays as it was
    for (int j = 0; j < 6; ++j) {
      field_omega_[static_cast<std::size_t>(j)].resize(kFeatures, 6);
      field_phase_[static_cast<std::size_t>(j)].resize(kFeatures);
      for (int k = 0; k < kFeatures; ++k) {
        for (int i = 0; i < 6; ++i) field_omega_[static_cast<std::size_t>(j)](k, i) = field_rng.normal();
        field_phase_[static_cast<std::size_t>(j)](k) = 2.0 * std::numbers::pi * field_rng.uniform();
      }
    }
  }
}

std::pair<Vec3, Vec3> Arm::field_error(const Pose& b) const {
  Eigen::Matrix<double, 6, 1> x;
  x.head<3>() = b.translation() / config_.noise_correlation_m;
  x.tail<3>() = geometry::log_so3(b.linear()) / config_.noise_correlation_rad;
  Vec3 dp = Vec3::Zero(), dr = Vec3::Zero();
  if (config_.noise_model != ArmNoiseModel::kPoseField) return {dp, dr};
  for (int j = 0; j < 6; ++j) {
    const auto& W = field_omega_[static_cast<std::size_t>(j)];
    const double K = static_cast<double>(W.rows());
    const double sum = ((W * x).array() + field_phase_[static_cast<std::size_t>(j)].array()).cos().sum();
    const double e = std::sqrt(2.0 / K) * sum;
    if (j < 3) {
      dp(j) = config_.position_noise_std * e;
    } else {
      dr(j - 3) = config_.rotation_noise_std * e;
    }
  }
  return {dp, dr};
}

std::optional<std::string> Arm::check(const Pose& b) const {
  std::ostringstream os;
  if (!b.matrix().allFinite()) return std::string("pose is not finite");
  const Mat3 R = b.linear();
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.0)
    return std::string("rotation is not orthonormal");
  const Vec3 pw = base_in_world_ * b.translation();
  for (int i = 0; i < 3; ++i) {
    if (pw(i) < config_.workspace_min(i) || pw(i) > config_.workspace_max(i)) {
      os.precision(4);
      os << "outside the workspace: world "
         << "xyz"[i] << " = " << pw(i) << " m not in [" << config_.workspace_min(i) << ", "
         << config_.workspace_max(i) << "]";
      return os.str();
    }
  }
  const double d = b.translation().norm();
  if (d > config_.max_reach * L_) {
    os.precision(4);
    os << "out of reach: " << d << " m from the base, the wire allows " << config_.max_reach * L_ << " m";
    return os.str();
  }
  return std::nullopt;
}

CommandResult Arm::command(const Pose& b_target) {
  CommandResult r;
  if (auto why = check(b_target)) {
    r.reason = *why;
    return r;
  }
  // Positioning noise in the world frame.
  const Pose target_w = base_in_world_ * b_target;
  Vec3 dp, dr;
  if (config_.noise_model == ArmNoiseModel::kPoseField) {
    std::tie(dp, dr) = field_error(b_target);
  } else {
    for (int i = 0; i < 3; ++i) dp(i) = rng_.normal(0.0, config_.position_noise_std);
    for (int i = 0; i < 3; ++i) dr(i) = rng_.normal(0.0, config_.rotation_noise_std);
  }
  Pose goal_w = target_w;
  goal_w.translation() += dp;
  goal_w.linear() = geometry::exp_so3(dr) * target_w.linear();
  goal_w.translation() = goal_w.translation().cwiseMax(config_.workspace_min).cwiseMin(config_.workspace_max);
  Pose goal = base_in_world_.inverse() * goal_w;
  const double d = goal.translation().norm();
  if (d > config_.max_reach * L_) goal.translation() *= config_.max_reach * L_ / d;
  r.accepted = true;
  r.goal = goal;
  state_.target = b_target;
  state_.goal = goal;
  state_.blocked = false;
  state_.blocked_reason.clear();
  start_ = state_.b;
  progress_ = 0.0;
  const double lin = (goal.translation() - start_.translation()).norm() / config_.max_linear_speed;
  const double ang =
      geometry::log_so3(start_.linear().transpose() * goal.linear()).norm() / config_.max_angular_speed;
  duration_ = std::max(lin, ang);
  state_.moving = duration_ > 0.0;
  if (!state_.moving) state_.b = goal;
  return r;
}

Pose Arm::advance(double dt) {
  if (!state_.moving || state_.blocked) return state_.b;
  progress_ = std::min(1.0, progress_ + dt / duration_);
  const Eigen::Quaterniond q0(start_.linear()), q1(state_.goal.linear());
  Pose b = Pose::Identity();
  b.linear() = q0.slerp(progress_, q1).toRotationMatrix();
  b.translation() = (1.0 - progress_) * start_.translation() + progress_ * state_.goal.translation();
  state_.b = b;
  if (progress_ >= 1.0) {
    state_.b = state_.goal;
    state_.moving = false;
  }
  return state_.b;
}

void Arm::halt() {
  state_.target = state_.b;
  state_.goal = state_.b;
  state_.moving = false;
  progress_ = 1.0;
}

void Arm::block(const Pose& b, const std::string& reason) {
  state_.b = b;
  state_.moving = false;
  state_.blocked = true;
  state_.blocked_reason = reason;
}

}  // namespace ftwire::sim
