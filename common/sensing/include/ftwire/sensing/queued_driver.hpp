#pragma once
/// @file A push-fed driver: the `sim` driver of the service (its DDS subscription callback
/// calls push()) and any other message source. Applies the same ordering rule and counters
/// as the Net F/T driver, so the service treats both alike.
///
/// Thread-safe: push() from one thread (e.g. a DDS listener), poll() from another.
#include <condition_variable>
#include <deque>
#include <mutex>

#include "ftwire/sensing/ft_driver.hpp"
#include "ftwire/sensing/sequence_tracker.hpp"

namespace ftwire::sensing {

struct QueuedDriverConfig {
  std::string name = "sim";
  double stale_timeout_s = 0.1;  ///< no push for this long → stats().stale, s
  std::size_t max_queue = 4096;  ///< oldest samples are dropped (and counted lost) beyond it
  std::uint32_t reorder_window = 1000;
};

class QueuedDriver final : public FtDriver {
 public:
  explicit QueuedDriver(QueuedDriverConfig config = {});

  [[nodiscard]] std::string name() const override { return config_.name; }
  [[nodiscard]] std::optional<std::string> start() override;
  void stop() override;
  using FtDriver::poll;
  std::size_t poll(std::vector<WrenchSample>& out, std::chrono::milliseconds timeout) override;
  [[nodiscard]] DriverStats stats() const override;

  /// Feeds one sample (sensor frame, driver flags may be preset). Ignored when not running.
  /// Non-finite wrenches are passed on (the pipeline flags them), never dropped here.
  void push(const WrenchSample& s);
  /// Counts a message that could not be converted (sets kFlagMalformed on the next sample).
  void push_malformed(const std::string& why);

 private:
  QueuedDriverConfig config_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<WrenchSample> queue_;
  SequenceTracker tracker_;
  DriverStats stats_;
  std::uint32_t pending_flags_ = 0;
  std::chrono::steady_clock::time_point last_push_{};
};

}  // namespace ftwire::sensing
