#include "ftwire/estimation/wire_state_flags.hpp"

#include <array>
#include <utility>

namespace ftwire::estimation::wire_flags {

std::string to_string(std::uint32_t flags) {
  if (flags == 0) return "ok";
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 10> kNames{{
      {kNan, "nan"},
      {kSaturated, "saturated"},
      {kSpike, "spike"},
      {kStale, "stale"},
      {kUncalibrated, "uncalibrated"},
      {kLost, "lost"},
      {kDeviceStatus, "device_status"},
      {kNoOrientation, "no_orientation"},
      {kMalformed, "malformed"},
      {kTaring, "taring"},
  }};
  std::string out;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if (flags & bit) {
      if (!out.empty()) out.push_back('|');
      out.append(name);
    }
  }
  for (int b = 0; b < 32; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((flags & bit) && !(known & bit)) {
      if (!out.empty()) out.push_back('|');
      out.append("bit");
      out.append(std::to_string(b));
    }
  }
  return out;
}

}  // namespace ftwire::estimation::wire_flags
