#include "ftwire/sensing/collision_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ftwire::sensing {

CollisionConfig CollisionConfig::for_wire(double c2, double L) {
  CollisionConfig c;
  c.torque_scale_nm = c2 / L;
  c.force_scale_n = c2 / (L * L);
  return c;
}

std::optional<std::string> CollisionConfig::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(torque_scale_nm) || !pos(force_scale_n))
    return "collision: torque_scale_nm and force_scale_n must be > 0";
  if (!pos(window_s)) return "collision.window_s must be > 0";
  if (!pos(threshold) || !pos(threshold_moving))
    return "collision: threshold and threshold_moving must be > 0";
  if (!(rearm_fraction > 0.0 && rearm_fraction <= 1.0)) return "collision.rearm_fraction must be in (0, 1]";
  if (!std::isfinite(holdoff_s) || holdoff_s < 0.0) return "collision.holdoff_s must be >= 0";
  if (average_samples < 1 || average_samples > 1000) return "collision.average_samples must be in [1, 1000]";
  if (!std::isfinite(max_hold_s) || max_hold_s < 0.0) return "collision.max_hold_s must be >= 0";
  if (!std::isfinite(noise_sigmas) || noise_sigmas < 0.0) return "collision.noise_sigmas must be >= 0";
  if (!pos(noise_time_s)) return "collision.noise_time_s must be > 0";
  if (noise_warmup_samples < 1 || noise_warmup_samples > 1000000)
    return "collision.noise_warmup_samples must be in [1, 1e6]";
  return std::nullopt;
}

CollisionDetector::CollisionDetector(const CollisionConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
}

void CollisionDetector::reset() {
  history_.clear();
  cumulative_pred_.setZero();
  armed_ = true;
  had_event_ = false;
  last_magnitude_ = 0.0;
  noise_ms_ = 0.0;
  noise_count_ = 0;
  last_unpredicted_motion_ns_.reset();
  pending_.reset();
}

double CollisionDetector::current_threshold() const {
  if (config_.noise_sigmas <= 0.0) return config_.threshold;
  return std::max(config_.threshold, config_.noise_sigmas * std::sqrt(noise_ms_));
}

void CollisionDetector::fire(const CollisionEvent& e, std::optional<CollisionEvent>& out) {
  out = e;
  armed_ = false;
  had_event_ = true;
  last_event_ns_ = e.stamp_ns;
}

Vec6 CollisionDetector::normalise(const Vec6& w) const {
  Vec6 r;
  r << w.head<3>() / config_.torque_scale_nm, w.tail<3>() / config_.force_scale_n;
  return r;
}

Vec6 CollisionDetector::denormalise(const Vec6& w) const {
  Vec6 r;
  r << w.head<3>() * config_.torque_scale_nm, w.tail<3>() * config_.force_scale_n;
  return r;
}

std::optional<CollisionEvent> CollisionDetector::update(const ProcessedSample& s, const MotionHint& hint) {
  // The prediction is an increment since the previous sample: accumulate it even for a
  // skipped sample so that later differences stay consistent.
  const bool have_pred = hint.predicted_delta && hint.predicted_delta->allFinite();
  if (have_pred) cumulative_pred_ += normalise(*hint.predicted_delta);
  if (hint.arm_moving && !have_pred) last_unpredicted_motion_ns_ = s.stamp_ns;

  std::optional<CollisionEvent> event;
  // A held still-threshold crossing is decided by the first arm state as new as its sample.
  if (pending_) {
    if (hint.state_stamp_ns && *hint.state_stamp_ns >= pending_->stamp_ns) {
      if (!hint.arm_moving || have_pred) fire(*pending_, event);  // arm was still: a collision
      pending_.reset();                                           // moving: motion may explain it
    } else if (static_cast<double>(s.stamp_ns - pending_->stamp_ns) > config_.max_hold_s * 1e9) {
      fire(*pending_, event);
      pending_.reset();
    }
  }
  if ((s.flags & config_.ignore_flags) != 0 || !s.wrench.allFinite()) return event;

  const auto window_ns = static_cast<std::int64_t>(config_.window_s * 1e9);
  while (!history_.empty() && s.stamp_ns - history_.front().t > window_ns) history_.pop_front();
  history_.push_back(Entry{s.stamp_ns, normalise(s.wrench), cumulative_pred_});
  if (history_.size() < 2) return event;

  // Means of the oldest and the newest k samples of the window (k = 1: the two end samples).
  const std::size_t k = std::max<std::size_t>(
      1, std::min(static_cast<std::size_t>(config_.average_samples), history_.size() / 2));
  Vec6 ref_a = Vec6::Zero(), ref_p = Vec6::Zero(), cur_a = Vec6::Zero(), cur_p = Vec6::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    ref_a += history_[i].a_hat;
    ref_p += history_[i].pred_hat;
    cur_a += history_[history_.size() - 1 - i].a_hat;
    cur_p += history_[history_.size() - 1 - i].pred_hat;
  }
  const double inv_k = 1.0 / static_cast<double>(k);
  const Vec6 measured = (cur_a - ref_a) * inv_k;
  const Vec6 unexplained = measured - (cur_p - ref_p) * inv_k;
  const std::int64_t ref_t = history_.front().t;
  // The jump spans [ref.t, cur.t]: unexplained motion anywhere in it (not only in the current
  // sample — the arm may have just stopped) gets the larger threshold.
  const bool motion_in_window = last_unpredicted_motion_ns_ && *last_unpredicted_motion_ns_ >= ref_t;
  const double theta_still = current_threshold();
  const double theta_moving = config_.threshold_moving * theta_still / config_.threshold;
  const double theta = motion_in_window ? theta_moving : theta_still;
  last_magnitude_ = unexplained.norm();
  if (config_.noise_sigmas > 0.0) {
    // Noise estimate from the samples judged with the still threshold that stay below it (a
    // contact does not inflate it; the first 10 samples are taken as they come); a plain mean
    // until the time constant's worth of samples.
    const bool warm = noise_count_ >= config_.noise_warmup_samples;
    if (!motion_in_window && armed_ && (noise_count_ < 10 || last_magnitude_ <= theta_still)) {
      ++noise_count_;
      const double dt = history_.size() >= 2
                            ? 1e-9 * static_cast<double>(history_.back().t - history_[history_.size() - 2].t)
                            : 0.0;
      const double alpha =
          std::max(1.0 / static_cast<double>(noise_count_), std::min(1.0, dt / config_.noise_time_s));
      noise_ms_ += alpha * (last_magnitude_ * last_magnitude_ - noise_ms_);
    }
    if (!warm) return event;
  }
  const bool holdoff_over =
      !had_event_ || static_cast<double>(s.stamp_ns - last_event_ns_) >= config_.holdoff_s * 1e9;
  if (!armed_ && holdoff_over && last_magnitude_ < config_.rearm_fraction * theta) armed_ = true;
  if (!armed_ || last_magnitude_ <= theta) return event;
  CollisionEvent e;
  e.stamp_ns = s.stamp_ns;
  e.reference_stamp_ns = ref_t;
  // Reported jump: this sample against the reference mean (for a step, the whole step even when
  // the test statistic averages the newest k samples and crosses after the first of them).
  const Entry& last = history_.back();
  const Vec6 measured_now = last.a_hat - ref_a * inv_k;
  e.wrench_jump = denormalise(measured_now - (last.pred_hat - ref_p * inv_k));
  e.measured_jump = denormalise(measured_now);
  e.magnitude = last_magnitude_;
  e.threshold = theta;
  const bool beyond_moving = last_magnitude_ > theta_moving;
  if (pending_) {
    // Already holding one: only a crossing that motion cannot explain replaces it.
    if (beyond_moving) {
      pending_.reset();
      fire(e, event);
    }
    return event;
  }
  // Still threshold, motion flag older than the sample: hold until an arm state covers it.
  const bool stale_flag = hint.state_stamp_ns && *hint.state_stamp_ns < s.stamp_ns;
  if (!motion_in_window && !have_pred && !beyond_moving && stale_flag) {
    pending_ = e;
  } else {
    fire(e, event);
  }
  return event;
}

}  // namespace ftwire::sensing
