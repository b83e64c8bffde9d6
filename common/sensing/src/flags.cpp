#include "ftwire/sensing/flags.hpp"

#include <array>
#include <utility>

namespace ftwire::sensing {

std::string flags_to_string(std::uint32_t flags) {
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 9> kNames{{
      {kFlagNonFinite, "nonfinite"},
      {kFlagSaturated, "saturated"},
      {kFlagSpike, "spike"},
      {kFlagStale, "stale"},
      {kFlagGap, "gap"},
      {kFlagMalformed, "malformed"},
      {kFlagDeviceStatus, "device_status"},
      {kFlagNoOrientation, "no_orientation"},
      {kFlagTaring, "taring"},
  }};
  std::string s;
  for (const auto& [bit, name] : kNames) {
    if ((flags & bit) == 0) continue;
    if (!s.empty()) s += '|';
    s += name;
    flags &= ~bit;
  }
  if (flags != 0) {
    if (!s.empty()) s += '|';
    s += "unknown";
  }
  return s.empty() ? "ok" : s;
}

}  // namespace ftwire::sensing
