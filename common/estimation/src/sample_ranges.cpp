#include "ftwire/estimation/sample_ranges.hpp"

#include <charconv>
#include <sstream>

namespace ftwire::estimation {
namespace {

bool integer(const std::string& s, std::int64_t& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::optional<std::string> SampleRanges::parse(const std::string& text, SampleRanges& out) {
  SampleRanges r;
  if (text.empty()) {
    out = r;
    return std::nullopt;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto colon = item.find(':');
    std::int64_t a = 0;
    std::int64_t b = 0;
    if (colon == std::string::npos || !integer(item.substr(0, colon), a) ||
        !integer(item.substr(colon + 1), b) || a > b)
      return "range '" + item +
             "': expected FIRST:LAST, integers with FIRST <= LAST (e.g. 0:754 or 0:150,302:754)";
    r.ranges_.emplace_back(a, b);
  }
  if (r.ranges_.empty() || text.back() == ',')
    return "range '" + text + "': expected FIRST:LAST[,FIRST:LAST...]";
  out = r;
  return std::nullopt;
}

bool SampleRanges::contains(std::int64_t index) const {
  if (ranges_.empty()) return true;
  for (const auto& [a, b] : ranges_)
    if (index >= a && index <= b) return true;
  return false;
}

}  // namespace ftwire::estimation
