#pragma once
/// @file The feedback rule of one controller step, as state without I/O: after a command is
/// sent, wait until the arm reports it settled (not moving, last_command_id == the command),
/// then average the valid wire states received after that moment (n of them, or adaptively until
/// precise enough: wrench_averager.hpp). Also watches
/// staleness of the wire-state stream. The service feeds it from DDS callbacks; a test or an
/// in-process loop can feed it directly. Times: ns of one monotonic clock. Not thread-safe.
#include <cstdint>
#include <optional>

#include "ftwire/control/safety.hpp"
#include "ftwire/control/wrench_averager.hpp"

namespace ftwire::control {

class FeedbackGate {
 public:
  FeedbackGate(int samples, double stale_timeout_s);
  /// `rule`: when the average of one step is complete (wrench_averager.hpp).
  FeedbackGate(const AveragingRule& rule, double stale_timeout_s);

  /// A task starts: staleness counts from now, and feedback is collected once the arm is
  /// settled on whatever it last executed (no command of ours outstanding).
  void begin(std::int64_t now_ns);
  /// Replaces the averaging rule from the next average on (e.g. longer near the goal).
  void set_rule(const AveragingRule& rule) { averager_ = WrenchAverager(rule); }
  /// Averages anew without a command (the arm stays settled): the next feedback is the
  /// samples from now on.
  void remeasure() { averager_.reset(); }
  /// A command with this id was sent: feedback restarts when the arm has settled on it.
  void command_sent(std::uint64_t id, std::int64_t now_ns);
  /// An arm state report (ArmState.moving, ArmState.last_command_id).
  void arm_state(bool moving, std::uint64_t last_command_id, std::int64_t now_ns);
  /// A wire-state sample a (N·m, N); `valid` false for flagged samples (not feedback).
  void wire_state(const Vec6& a, bool valid, std::int64_t now_ns);

  /// The arm has settled on the outstanding command (or none is outstanding).
  [[nodiscard]] bool settled() const { return settled_; }
  /// The averaged ã once n valid samples arrived after settling.
  [[nodiscard]] std::optional<Vec6> feedback() const { return averager_.mean(); }
  /// Covariance of that average, (N·m, N)² (nothing with fewer than 3 samples).
  [[nodiscard]] std::optional<Mat6> feedback_covariance() const { return averager_.mean_covariance(); }
  /// Samples in the average so far.
  [[nodiscard]] int samples() const { return averager_.count(); }
  [[nodiscard]] bool stale(std::int64_t now_ns) const { return monitor_.stale(now_ns); }
  [[nodiscard]] const StalenessMonitor& monitor() const { return monitor_; }
  /// ns since the outstanding command was sent (0 if none).
  [[nodiscard]] std::int64_t waiting_ns(std::int64_t now_ns) const {
    return pending_ ? now_ns - sent_ns_ : 0;
  }

 private:
  WrenchAverager averager_;
  StalenessMonitor monitor_;
  std::optional<std::uint64_t> expected_;  ///< id the arm must report; none = any
  bool pending_ = false;
  bool settled_ = false;
  std::int64_t sent_ns_ = 0;
};

}  // namespace ftwire::control
