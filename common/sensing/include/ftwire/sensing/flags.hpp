#pragma once
/// @file Fault and status flags carried by every sample.
///
/// A flagged sample is passed on WITH its flag: no stage drops a sample or clears a flag that
/// an earlier stage set. Consumers decide with is_valid() (or their own mask).
#include <cstdint>
#include <string>

namespace ftwire::sensing {

/// Bit values of WrenchSample::flags / ProcessedSample::flags.
enum Flag : std::uint32_t {
  kFlagNone = 0,
  /// A wrench component is NaN or ±Inf (input, or a stage produced it).
  kFlagNonFinite = 1u << 0,
  /// |raw axis| reached its saturation limit (see ProcessedSample::saturated_axes).
  kFlagSaturated = 1u << 1,
  /// Robust jump test: the sample is far from the median of a short window (MAD units).
  kFlagSpike = 1u << 2,
  /// No sample for longer than the staleness timeout; set on the heartbeat sample that
  /// Pipeline::check_stale() emits while the stream is silent (it repeats the last value).
  kFlagStale = 1u << 3,
  /// Informational: samples were lost (sequence gap) just before this one.
  kFlagGap = 1u << 4,
  /// Informational: a malformed datagram/message was received since the previous sample.
  kFlagMalformed = 1u << 5,
  /// The device reported a non-zero status word (masked by the driver's status mask).
  kFlagDeviceStatus = 1u << 6,
  /// Gravity compensation is enabled but no base orientation has been supplied yet: the
  /// gripper's weight was NOT removed.
  kFlagNoOrientation = 1u << 7,
  /// Informational: a tare is being collected; the previous bias is still applied.
  kFlagTaring = 1u << 8,
};

/// Flags that make a sample unfit for estimation (everything but the informational ones).
inline constexpr std::uint32_t kInvalidMask =
    kFlagNonFinite | kFlagSaturated | kFlagSpike | kFlagStale | kFlagDeviceStatus | kFlagNoOrientation;

/// True when no flag of kInvalidMask is set.
inline constexpr bool is_valid(std::uint32_t flags) { return (flags & kInvalidMask) == 0; }

/// Human-readable list, e.g. "nonfinite|spike" ("ok" when no flag is set).
std::string flags_to_string(std::uint32_t flags);

}  // namespace ftwire::sensing
