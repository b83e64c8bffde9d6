#pragma once
/// @file A one-slot mailbox between a producer (a DDS callback) and a worker thread: put()
/// overwrites an unconsumed value (counted as skipped), so the worker always processes the
/// newest value and a slow worker never builds a backlog.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

namespace ftwire::estimation {

template <class T>
class LatestMailbox {
 public:
  /// Stores `value`; if the previous value was not taken yet it is discarded and counted.
  void put(T value) {
    {
      std::lock_guard lock(mutex_);
      if (slot_) ++skipped_;
      slot_ = std::move(value);
    }
    cv_.notify_one();
  }
  /// Waits at most `timeout` for a value; nothing on timeout or after close().
  std::optional<T> take(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return slot_.has_value() || closed_; });
    std::optional<T> out;
    if (slot_) {
      out = std::move(slot_);
      slot_.reset();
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
  /// Values overwritten before the worker took them.
  std::uint64_t skipped() const {
    std::lock_guard lock(mutex_);
    return skipped_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<T> slot_;
  std::uint64_t skipped_ = 0;
  bool closed_ = false;
};

}  // namespace ftwire::estimation
