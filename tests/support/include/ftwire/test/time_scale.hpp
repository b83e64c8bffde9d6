#pragma once
/// @file FTWIRE_TEST_TIME_SCALE: the factor on wall-clock budgets and waits of tests in sanitizer
/// builds (set by the asan / tsan test presets), whose binaries run several times slower. The
/// assertions stay the same; only how long a test waits for something changes.
#include <chrono>
#include <cstdint>
#include <cstdlib>

namespace ftwire::test {

/// The environment's FTWIRE_TEST_TIME_SCALE, at least 1 (1 when unset or not a number).
inline double time_scale() {
  const char* s = std::getenv("FTWIRE_TEST_TIME_SCALE");
  const double v = s != nullptr ? std::strtod(s, nullptr) : 1.0;
  return v >= 1.0 ? v : 1.0;
}

/// A wait `d` multiplied by time_scale(), ms.
template <class Rep, class Period>
std::chrono::milliseconds scaled(std::chrono::duration<Rep, Period> d) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(
      static_cast<double>(std::chrono::duration_cast<std::chrono::milliseconds>(d).count()) * time_scale()));
}

}  // namespace ftwire::test
