#pragma once
/// @file Encoding of WireState.flags, shared by its producer (`ftwire-sensing`) and its
/// consumers (`ftwire-shape`, `ftwire-identify`, `ftwire-arm`), so that both sides agree on what
/// "valid" means.
///
/// The source of record is idl/wire_msgs/msg/WireState.idl: every bit is a FLAG_ constant there,
/// documented as "invalid" (drop the sample) or "advisory" (the wrench is right), and
/// INVALID_MASK is the OR of the invalid ones. These constants mirror it (static_assert in the
/// sensing service; test_wire_flags_doc parses the IDL's comments and the README's flag table):
///
/// | bit | name | from sensing flag | kind |
/// |---|---|---|---|
/// | 1 | kNan | nonfinite | invalid |
/// | 2 | kSaturated | saturated | invalid |
/// | 4 | kSpike | spike | invalid |
/// | 8 | kStale | stale (heartbeat while the sensor is silent) | invalid |
/// | 16 | kUncalibrated | no calibration configured/loaded | advisory |
/// | 32 | kLost | gap: samples were lost just before this one | advisory |
/// | 1<<16 | kDeviceStatus | device_status (Net F/T status word) | invalid |
/// | 1<<17 | kNoOrientation | no_orientation (gripper weight NOT removed yet) | invalid |
/// | 1<<18 | kMalformed | malformed message/datagram since the previous sample | advisory |
/// | 1<<19 | kTaring | a tare is being collected (previous bias applied) | advisory |
#include <cstdint>
#include <string>

namespace ftwire::estimation::wire_flags {

inline constexpr std::uint32_t kNan = 1u;
inline constexpr std::uint32_t kSaturated = 2u;
inline constexpr std::uint32_t kSpike = 4u;
inline constexpr std::uint32_t kStale = 8u;
inline constexpr std::uint32_t kUncalibrated = 16u;
inline constexpr std::uint32_t kLost = 32u;
inline constexpr std::uint32_t kDeviceStatus = 1u << 16;
inline constexpr std::uint32_t kNoOrientation = 1u << 17;
inline constexpr std::uint32_t kMalformed = 1u << 18;
inline constexpr std::uint32_t kTaring = 1u << 19;

/// Flags that make a wire state unfit for estimation and control (WireState_Constants::INVALID_MASK).
inline constexpr std::uint32_t kInvalidMask =
    kNan | kSaturated | kSpike | kStale | kDeviceStatus | kNoOrientation;

/// True when no flag of kInvalidMask is set.
inline constexpr bool is_valid(std::uint32_t flags) { return (flags & kInvalidMask) == 0; }

/// Human-readable list, e.g. "nan|lost" ("ok" when no flag is set; unknown bits as "bit<n>").
std::string to_string(std::uint32_t flags);

}  // namespace ftwire::estimation::wire_flags
