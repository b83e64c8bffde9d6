#pragma once
/// @file Ordering rule shared by the drivers: accept only samples newer than the last one,
/// count gaps, duplicates and reordered (older) samples.
///
/// Sequence numbers are compared modulo 2^32 (RDT sequences are uint32 and wrap): the signed
/// difference d = (int32)(seq − last). d > 0: new (d − 1 samples lost); d == 0: duplicate;
/// −window ≤ d < 0: reordered (older, dropped). d < −window is taken as a restart of the source
/// (device reboot): the tracker resynchronises on it and counts a resync.
#include <cstdint>

namespace ftwire::sensing {

class SequenceTracker {
 public:
  enum class Verdict { kAccept, kDuplicate, kReordered };
  struct Result {
    Verdict verdict = Verdict::kAccept;
    std::uint64_t lost = 0;  ///< samples missing before this one (only for kAccept)
    bool resync = false;     ///< accepted as a restart of the sequence
  };

  /// `reorder_window`: how far back (in sequence numbers) a sample counts as reordered
  /// rather than as a restart of the source.
  explicit SequenceTracker(std::uint32_t reorder_window = 1000) : window_(reorder_window) {}

  /// Classifies `seq` (low 32 bits are used) and, when accepted, makes it the last one.
  Result update(std::uint32_t seq);
  /// Forgets the last sequence (next sample is accepted without gap accounting).
  void reset() { has_last_ = false; }
  [[nodiscard]] bool has_last() const { return has_last_; }
  [[nodiscard]] std::uint32_t last() const { return last_; }

 private:
  std::uint32_t window_;
  std::uint32_t last_ = 0;
  bool has_last_ = false;
};

}  // namespace ftwire::sensing
