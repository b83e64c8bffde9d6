#include "ftwire/sensing/sequence_tracker.hpp"

namespace ftwire::sensing {

SequenceTracker::Result SequenceTracker::update(std::uint32_t seq) {
  Result r;
  if (!has_last_) {
    has_last_ = true;
    last_ = seq;
    return r;
  }
  const auto d = static_cast<std::int32_t>(seq - last_);  // modulo-2^32 difference
  if (d == 0) {
    r.verdict = Verdict::kDuplicate;
    return r;
  }
  if (d < 0) {
    if (static_cast<std::int64_t>(d) >= -static_cast<std::int64_t>(window_)) {
      r.verdict = Verdict::kReordered;
      return r;
    }
    r.resync = true;  // far in the past: the source restarted its numbering
  } else {
    r.lost = static_cast<std::uint64_t>(d) - 1;
  }
  last_ = seq;
  return r;
}

}  // namespace ftwire::sensing
