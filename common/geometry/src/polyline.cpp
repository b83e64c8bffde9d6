#include "ftwire/geometry/polyline.hpp"

#include <algorithm>

namespace ftwire::geometry {

std::optional<std::vector<Vec3>> resample_equal_arc(const std::vector<Vec3>& points, int m,
                                                    std::string& error) {
  if (points.size() < 2 || m < 2) {
    error = "resampling needs at least 2 points in and out (got " + std::to_string(points.size()) + " → " +
            std::to_string(m) + ")";
    return std::nullopt;
  }
  std::vector<double> s(points.size(), 0.0);  // arc length at each input point
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      error = "polyline point " + std::to_string(i) + " is not finite";
      return std::nullopt;
    }
    if (i > 0) s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  }
  const double total = s.back();
  if (!(total > 0.0)) {
    error = "the polyline has zero length";
    return std::nullopt;
  }
  std::vector<Vec3> out(static_cast<std::size_t>(m));
  std::size_t seg = 0;
  for (int k = 0; k < m; ++k) {
    const double t = total * static_cast<double>(k) / static_cast<double>(m - 1);
    while (seg + 2 < points.size() && s[seg + 1] < t) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double u = len > 0.0 ? std::clamp((t - s[seg]) / len, 0.0, 1.0) : 0.0;
    out[static_cast<std::size_t>(k)] = (1.0 - u) * points[seg] + u * points[seg + 1];
  }
  out.front() = points.front();
  out.back() = points.back();
  return out;
}

}  // namespace ftwire::geometry
