#pragma once
/// @file Health publisher: a thread that publishes wire_msgs/Health at a fixed rate (1 Hz by
/// default) with state, message rates in and out, last error, resident memory and CPU use, and
/// what discovery sees: the peers alive and, under DDS Security, those whose handshake stalled.
#include <wire_msgs/msg/HealthPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/topics.hpp"

namespace ftwire::dds {

enum class HealthState : std::uint8_t { kStarting = 0, kOk = 1, kDegraded = 2, kError = 3, kStopping = 4 };

/// Health.peers_unauthenticated names every peer whose DDS Security handshake has not (yet)
/// completed; one discovered this long ago (s) makes an ok service report itself degraded, the
/// peer named in last_error: a handshake normally completes within 2 s, also on a loaded 2-core
/// machine, and one that stalls (seen with Fast DDS 2.9 under load: its resends did not finish
/// it in minutes) leaves the pair without any topic. dds::HandshakeWatch acts on it.
inline constexpr double kHandshakeStallS = 5.0;

/// An ok service that reports an error (set_error) is degraded for this long (s) after its last
/// error, then ok again; last_error keeps the text. A service degraded for good says so with
/// set_state(kDegraded).
inline constexpr double kDegradedHoldS = 30.0;

class HealthPublisher {
 public:
  /// `degraded_hold_s`: see kDegradedHoldS.
  HealthPublisher(std::shared_ptr<Participant> participant, std::string service, double rate_hz = 1.0,
                  double degraded_hold_s = kDegradedHoldS);
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  /// Counts one message received / published (thread-safe, lock-free).
  void count_in(std::uint64_t n = 1) { in_.fetch_add(n, std::memory_order_relaxed); }
  void count_out(std::uint64_t n = 1) { out_.fetch_add(n, std::memory_order_relaxed); }
  void set_state(HealthState s) {
    degraded_by_error_.store(false);
    state_.store(s);
  }
  HealthState state() const { return state_.load(); }
  /// Records the last error and makes an ok service degraded until degraded_hold_s after the
  /// last error (checked at each report).
  void set_error(const std::string& e);
  /// Publishes one report now (also called by the thread; safe from any thread).
  void publish_now();
  /// Stops the thread after one last report with state kStopping.
  void stop();

 private:
  void run();
  std::shared_ptr<Participant> participant_;
  Publisher<wire_msgs::msg::HealthPubSubType> writer_;
  std::string service_;
  std::string host_;
  double period_s_;
  std::atomic<std::uint64_t> in_{0};
  std::atomic<std::uint64_t> out_{0};
  std::atomic<HealthState> state_{HealthState::kStarting};
  std::atomic<bool> degraded_by_error_{false};  ///< degraded by set_error, not by set_state
  double degraded_hold_s_;
  std::chrono::steady_clock::time_point last_error_at_;  ///< guarded by mutex_
  std::mutex mutex_;
  std::mutex report_mutex_;  ///< one publish_now at a time (the thread's and a caller's)
  std::condition_variable cv_;
  bool stopping_ = false;
  std::string last_error_;
  std::uint64_t last_in_ = 0;
  std::uint64_t last_out_ = 0;
  double last_cpu_ = 0.0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_report_;
  std::thread thread_;
};

}  // namespace ftwire::dds
