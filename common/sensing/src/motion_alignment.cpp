#include "ftwire/sensing/motion_alignment.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sensing {

std::optional<std::string> MotionAlignmentConfig::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(max_wait_s)) return "motion alignment: max_wait_s must be > 0";
  if (!pos(max_interval_s)) return "motion alignment: max_interval_s must be > 0";
  if (!(std::isfinite(max_condition) && max_condition >= 1.0))
    return "motion alignment: max_condition must be >= 1";
  if (!pos(history_s)) return "motion alignment: history_s must be > 0";
  if (auto e = filter.validate()) return "motion alignment: " + *e;
  return std::nullopt;
}

namespace {
const MotionAlignmentConfig& checked(const MotionAlignmentConfig& c) {
  if (auto e = c.validate()) throw std::invalid_argument(*e);
  return c;
}
}  // namespace

MotionAligner::MotionAligner(const MotionAlignmentConfig& config)
    : config_(checked(config)), filter_(config.filter) {}

Vec6 MotionAligner::filtered(const Vec6& raw_delta) {
  raw_cumulative_ += raw_delta;
  const Vec6 y = filter_.apply(raw_cumulative_);
  Vec6 d = y - filtered_cumulative_;
  filtered_cumulative_ = y;
  return d;
}

void MotionAligner::reset() {
  queue_.clear();
  intervals_.clear();
  last_arm_.reset();
  next_chain_ = 1;
  last_stamp_.reset();
  filter_.reset();
  raw_cumulative_.setZero();
  filtered_cumulative_.setZero();
}

void MotionAligner::release_unpredicted(const ProcessedSample& s, std::vector<AlignedSample>& out) {
  AlignedSample r{s, {}};
  if (last_arm_) {
    r.hint.arm_moving = last_arm_->moving;
    r.hint.state_stamp_ns = last_arm_->stamp_ns;
  }
  out.push_back(r);
  (void)filtered(Vec6::Zero());  // the filter steps with every sample, as the pipeline's does
  last_stamp_ = std::max(last_stamp_.value_or(s.stamp_ns), s.stamp_ns);
}

std::deque<MotionAligner::Interval>::const_iterator MotionAligner::find_interval(std::int64_t t) const {
  return std::lower_bound(intervals_.begin(), intervals_.end(), t,
                          [](const Interval& iv, std::int64_t x) { return iv.stamp_ns < x; });
}

Vec6 MotionAligner::cumulative_at(const std::deque<Interval>::const_iterator& it, std::int64_t t) {
  const Interval& prev = *(it - 1);
  const double alpha = std::clamp(
      static_cast<double>(t - prev.stamp_ns) / static_cast<double>(it->stamp_ns - prev.stamp_ns), 0.0, 1.0);
  return it->cumulative_start + alpha * *it->delta;
}

void MotionAligner::release_covered(std::vector<AlignedSample>& out) {
  while (!queue_.empty() && last_arm_ && queue_.front().stamp_ns <= last_arm_->stamp_ns) {
    const ProcessedSample s = queue_.front();
    queue_.pop_front();
    // The interval (previous state, *it] that holds the sample's stamp.
    const auto it = find_interval(s.stamp_ns);
    if (it == intervals_.begin()) {  // at or before the oldest arm state kept: no interval
      release_unpredicted(s, out);
      continue;
    }
    AlignedSample r{s, {}};
    r.hint.arm_moving = it->moving;
    r.hint.state_stamp_ns = it->stamp_ns;
    if (it->delta) {
      // Predicted change since the last released sample t_l: C(t) − C(t_l) when t_l lies on the
      // same chain; since the chain began when t_l is before it (the motion in between had no
      // prediction, so the detector judged it with threshold_moving); within this interval only
      // when t_l is older than the history.
      const Vec6 c = cumulative_at(it, s.stamp_ns);
      Vec6 delta = c;
      if (last_stamp_) {
        const auto il = find_interval(*last_stamp_);
        if (il == intervals_.begin()) {
          delta = c - cumulative_at(it, *last_stamp_);
        } else if (il != intervals_.end() && il->delta && il->chain == it->chain) {
          delta = c - cumulative_at(il, *last_stamp_);
        }
      }
      r.hint.predicted_delta = filtered(delta);
    } else {
      (void)filtered(Vec6::Zero());
    }
    out.push_back(r);
    last_stamp_ = std::max(last_stamp_.value_or(s.stamp_ns), s.stamp_ns);
  }
}

void MotionAligner::add_sample(const ProcessedSample& s, std::vector<AlignedSample>& out) {
  if ((!queue_.empty() && s.stamp_ns < queue_.back().stamp_ns) ||
      (last_stamp_ && s.stamp_ns < *last_stamp_)) {
    release_unpredicted(s, out);  // out of order
    return;
  }
  queue_.push_back(s);
  release_covered(out);
  const auto max_wait_ns = static_cast<std::int64_t>(config_.max_wait_s * 1e9);
  while (!queue_.empty() && queue_.front().stamp_ns < s.stamp_ns - max_wait_ns) {
    release_unpredicted(queue_.front(), out);
    queue_.pop_front();
  }
}

bool MotionAligner::add_arm_state(const ArmMotionState& st, std::vector<AlignedSample>& out) {
  if (!st.b.matrix().allFinite() || (last_arm_ && st.stamp_ns <= last_arm_->stamp_ns)) return false;
  Interval iv;
  iv.stamp_ns = st.stamp_ns;
  iv.moving = st.moving;
  if (last_arm_) {
    const ArmMotionState& prev = *last_arm_;
    iv.moving = prev.moving || st.moving;
    const double dt = 1e-9 * static_cast<double>(st.stamp_ns - prev.stamp_ns);
    // The interval's whole predicted wrench change J⁻¹ · log(b_prev⁻¹ · b), N·m and N.
    if (st.jacobian && st.jacobian->allFinite() && dt <= config_.max_interval_s) {
      const Vec6 xi = geometry::log_se3(prev.b.inverse() * st.b);
      const Eigen::JacobiSVD<Mat6> svd(*st.jacobian, Eigen::ComputeFullU | Eigen::ComputeFullV);
      const auto& sv = svd.singularValues();
      if (xi.allFinite() && sv(5) > 0.0 && sv(0) / sv(5) <= config_.max_condition) iv.delta = svd.solve(xi);
    }
    if (iv.delta) {
      const Interval& before = intervals_.back();
      if (before.delta) {
        iv.chain = before.chain;
        iv.cumulative_start = before.cumulative_start + *before.delta;
      } else {
        iv.chain = next_chain_++;
      }
    }
  }
  intervals_.push_back(iv);
  last_arm_ = st;
  const auto cutoff = st.stamp_ns - static_cast<std::int64_t>(config_.history_s * 1e9);
  while (intervals_.size() >= 2 && intervals_[1].stamp_ns <= cutoff) intervals_.pop_front();
  release_covered(out);
  return true;
}

void MotionAligner::flush(std::vector<AlignedSample>& out) {
  for (const auto& s : queue_) release_unpredicted(s, out);
  queue_.clear();
}

}  // namespace ftwire::sensing
