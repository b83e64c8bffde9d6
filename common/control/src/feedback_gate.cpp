#include "ftwire/control/feedback_gate.hpp"

namespace ftwire::control {

FeedbackGate::FeedbackGate(int samples, double stale_timeout_s)
    : averager_(samples), monitor_(stale_timeout_s) {}

FeedbackGate::FeedbackGate(const AveragingRule& rule, double stale_timeout_s)
    : averager_(rule), monitor_(stale_timeout_s) {}

void FeedbackGate::begin(std::int64_t now_ns) {
  monitor_.reset(now_ns);
  averager_.reset();
  expected_.reset();
  pending_ = false;
  settled_ = false;  // wait for one arm report saying it is not moving
}

void FeedbackGate::command_sent(std::uint64_t id, std::int64_t now_ns) {
  averager_.reset();
  expected_ = id;
  pending_ = true;
  settled_ = false;
  sent_ns_ = now_ns;
}

void FeedbackGate::arm_state(bool moving, std::uint64_t last_command_id, std::int64_t /*now_ns*/) {
  if (settled_) return;  // samples already count; a later report changes nothing for this step
  if (moving) return;
  if (expected_ && last_command_id != *expected_) return;
  settled_ = true;
  pending_ = false;
  averager_.reset();  // only samples received after this moment are feedback
}

void FeedbackGate::wire_state(const Vec6& a, bool valid, std::int64_t now_ns) {
  if (!valid || !a.allFinite()) return;
  monitor_.valid_sample(now_ns);
  if (settled_) averager_.add(a);
}

}  // namespace ftwire::control
