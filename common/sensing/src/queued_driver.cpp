#include "ftwire/sensing/queued_driver.hpp"

#include "ftwire/sensing/flags.hpp"

namespace ftwire::sensing {

QueuedDriver::QueuedDriver(QueuedDriverConfig config)
    : config_(std::move(config)), tracker_(config_.reorder_window) {}

std::optional<std::string> QueuedDriver::start() {
  if (!(config_.stale_timeout_s > 0.0)) return config_.name + ": stale_timeout_s must be > 0";
  if (config_.max_queue == 0) return config_.name + ": max_queue must be > 0";
  std::lock_guard lock(mutex_);
  stats_ = DriverStats{};
  stats_.running = true;
  queue_.clear();
  tracker_.reset();
  pending_flags_ = 0;
  last_push_ = std::chrono::steady_clock::now();
  return std::nullopt;
}

void QueuedDriver::stop() {
  {
    std::lock_guard lock(mutex_);
    stats_.running = false;
  }
  cv_.notify_all();
}

void QueuedDriver::push(const WrenchSample& s) {
  {
    std::lock_guard lock(mutex_);
    if (!stats_.running) return;
    ++stats_.received;
    const auto v = tracker_.update(static_cast<std::uint32_t>(s.sequence));
    if (v.verdict == SequenceTracker::Verdict::kDuplicate) {
      ++stats_.duplicates;
      return;
    }
    if (v.verdict == SequenceTracker::Verdict::kReordered) {
      ++stats_.reordered;
      return;
    }
    if (v.resync) ++stats_.resyncs;
    if (v.lost > 0) {
      stats_.lost += v.lost;
      pending_flags_ |= kFlagGap;
    }
    WrenchSample c = s;
    c.flags |= pending_flags_;
    pending_flags_ = 0;
    if (queue_.size() >= config_.max_queue) {
      queue_.pop_front();
      ++stats_.lost;
      c.flags |= kFlagGap;
    }
    queue_.push_back(c);
    last_push_ = std::chrono::steady_clock::now();
    stats_.stale = false;
  }
  cv_.notify_one();
}

void QueuedDriver::push_malformed(const std::string& why) {
  std::lock_guard lock(mutex_);
  if (!stats_.running) return;
  ++stats_.received;
  ++stats_.malformed;
  pending_flags_ |= kFlagMalformed;
  stats_.last_error = config_.name + ": malformed message: " + why;
}

std::size_t QueuedDriver::poll(std::vector<WrenchSample>& out, std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  if (!stats_.running) return 0;
  cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || !stats_.running; });
  const std::size_t n = queue_.size();
  for (const auto& s : queue_) {
    out.push_back(s);
    stats_.last_sample_ns = s.stamp_ns;
  }
  stats_.published += n;
  queue_.clear();
  const auto silent = std::chrono::steady_clock::now() - last_push_;
  if (n == 0 && silent > std::chrono::duration<double>(config_.stale_timeout_s) && !stats_.stale) {
    stats_.stale = true;
    ++stats_.stale_events;
  }
  return n;
}

DriverStats QueuedDriver::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace ftwire::sensing
