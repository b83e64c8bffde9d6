#include "ftwire/sensing/collision_detector.hpp"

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
  last_unpredicted_motion_ns_.reset();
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
  if ((s.flags & config_.ignore_flags) != 0 || !s.wrench.allFinite()) return std::nullopt;

  const auto window_ns = static_cast<std::int64_t>(config_.window_s * 1e9);
  while (!history_.empty() && s.stamp_ns - history_.front().t > window_ns) history_.pop_front();
  const Entry cur{s.stamp_ns, normalise(s.wrench), cumulative_pred_};
  std::optional<CollisionEvent> event;
  if (!history_.empty()) {
    const Entry& ref = history_.front();
    const Vec6 measured = cur.a_hat - ref.a_hat;
    const Vec6 unexplained = measured - (cur.pred_hat - ref.pred_hat);
    // The jump cur − ref spans [ref.t, cur.t]: unexplained motion anywhere in it (not only in
    // the current sample — the arm may have just stopped) gets the larger threshold.
    const bool motion_in_window = last_unpredicted_motion_ns_ && *last_unpredicted_motion_ns_ >= ref.t;
    const double theta = motion_in_window ? config_.threshold_moving : config_.threshold;
    last_magnitude_ = unexplained.norm();
    const bool holdoff_over =
        !had_event_ || static_cast<double>(s.stamp_ns - last_event_ns_) >= config_.holdoff_s * 1e9;
    if (!armed_ && holdoff_over && last_magnitude_ < config_.rearm_fraction * theta) armed_ = true;
    if (armed_ && last_magnitude_ > theta) {
      CollisionEvent e;
      e.stamp_ns = s.stamp_ns;
      e.reference_stamp_ns = ref.t;
      e.wrench_jump = denormalise(unexplained);
      e.measured_jump = denormalise(measured);
      e.magnitude = last_magnitude_;
      e.threshold = theta;
      event = e;
      armed_ = false;
      had_event_ = true;
      last_event_ns_ = s.stamp_ns;
    }
  }
  history_.push_back(cur);
  return event;
}

}  // namespace ftwire::sensing
