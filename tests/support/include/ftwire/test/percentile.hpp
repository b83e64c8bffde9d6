#pragma once
/// @file Order statistics of latency samples for the benchmarks and the soak (nearest-rank).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace ftwire::test {

/// Nearest-rank q-quantile (q in [0, 1]) of latencies in ns, returned in ms; NaN when empty.
inline double percentile_ms(std::vector<std::int64_t> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(q * static_cast<double>(v.size())) - 1.0;
  const auto i = static_cast<std::size_t>(std::clamp(rank, 0.0, static_cast<double>(v.size() - 1)));
  return static_cast<double>(v[i]) * 1e-6;
}

}  // namespace ftwire::test
