#pragma once
/// @file Encoding of WireState.flags, shared by its producer (`ftwire-sensing`) and its
/// consumers (`ftwire-shape`, controllers), so that both sides agree on what "valid" means.
///
/// Bits 0–5 are the IDL constants (wire_msgs::msg::WireState_Constants, checked by a
/// static_assert in the sensing service). The sensing library (ftwire::sensing flags.hpp) has
/// more detail than the IDL; the flags without an IDL constant are carried in bits 16–19:
///
/// | bit | name | from sensing flag | invalid? |
/// |---|---|---|---|
/// | 1 | kNan | nonfinite | yes |
/// | 2 | kSaturated | saturated | yes |
/// | 4 | kSpike | spike | yes |
/// | 8 | kStale | stale (heartbeat while the sensor is silent) | yes |
/// | 16 | kUncalibrated | no calibration configured/loaded | no |
/// | 32 | kLost | gap: samples were lost just before this one | no |
/// | 1<<16 | kDeviceStatus | device_status (Net F/T status word) | yes |
/// | 1<<17 | kNoOrientation | no_orientation (gripper weight NOT removed yet) | yes |
/// | 1<<18 | kMalformed | malformed message/datagram since the previous sample | no |
/// | 1<<19 | kTaring | a tare is being collected (previous bias applied) | no |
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

/// Flags that make a wire state unfit for estimation.
inline constexpr std::uint32_t kInvalidMask =
    kNan | kSaturated | kSpike | kStale | kDeviceStatus | kNoOrientation;

/// True when no flag of kInvalidMask is set.
inline constexpr bool is_valid(std::uint32_t flags) { return (flags & kInvalidMask) == 0; }

/// Human-readable list, e.g. "nan|lost" ("ok" when no flag is set; unknown bits as "bit<n>").
std::string to_string(std::uint32_t flags);

}  // namespace ftwire::estimation::wire_flags
