#include "system/stats.hpp"

#include <algorithm>
#include <cmath>

namespace ftwire::cli::system {

Summary summarize(const std::vector<double>& values) {
  Summary s;
  double sum = 0.0;
  s.max = -INFINITY;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++s.n;
    sum += v;
    s.max = std::max(s.max, v);
  }
  if (s.n == 0) {
    s.mean = s.max = std::nan("");
    return s;
  }
  s.mean = sum / s.n;
  double ss = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) ss += (v - s.mean) * (v - s.mean);
  }
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  return s;
}

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const Summary& s) {
  return {{"n", s.n},
          {"mean", finite_or_null(s.mean)},
          {"std", finite_or_null(s.std)},
          {"max", finite_or_null(s.max)}};
}

}  // namespace ftwire::cli::system
