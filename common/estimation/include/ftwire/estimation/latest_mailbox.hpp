#pragma once
/// @file A bounded mailbox between a producer (a DDS callback) and a worker thread. It keeps the
/// newest `capacity` values: a short burst (the OS holding the worker back for a few ms) is
/// absorbed and every sample processed, while a worker that is slower than the stream on
/// average never builds more than `capacity` values of backlog (older ones are dropped and
/// counted). capacity 1 means "always process the newest value only".
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>

namespace ftwire::estimation {

template <class T>
class LatestMailbox {
 public:
  explicit LatestMailbox(std::size_t capacity = 1) : capacity_(capacity == 0 ? 1 : capacity) {}

  /// Stores `value`; if `capacity` values are already waiting the oldest is dropped and counted.
  void put(T value) {
    {
      std::lock_guard lock(mutex_);
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++skipped_;
      }
      queue_.push_back(std::move(value));
    }
    cv_.notify_one();
  }
  /// Waits at most `timeout` for a value (oldest first); nothing on timeout or after close().
  std::optional<T> take(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !queue_.empty() || closed_; });
    std::optional<T> out;
    if (!queue_.empty()) {
      out = std::move(queue_.front());
      queue_.pop_front();
    }
    return out;
  }
  /// Wakes a waiting take() for good (shutdown).
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    cv_.notify_all();
  }
  /// Values dropped before the worker took them.
  std::uint64_t skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
  }
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<T> queue_;
  std::uint64_t skipped_ = 0;
  bool closed_ = false;
};

}  // namespace ftwire::estimation
