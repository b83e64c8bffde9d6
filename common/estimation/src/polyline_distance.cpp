#include "ftwire/estimation/polyline_distance.hpp"

#include <cmath>
#include <limits>

#include "ftwire/rod/closest_point.hpp"

namespace ftwire::estimation {

double distance_to_polyline(const std::vector<geometry::Vec3>& nodes, const geometry::Vec3& x) {
  if (nodes.size() < 2) return std::numeric_limits<double>::infinity();
  return std::sqrt(rod::closest_point(nodes, x, 0).distance2);
}

MarkerError marker_error(const std::vector<geometry::Vec3>& polyline,
                         const std::vector<geometry::Vec3>& markers) {
  MarkerError e;
  if (polyline.size() < 2) {
    e.error = "estimated shape has " + std::to_string(polyline.size()) + " points, need at least 2";
    return e;
  }
  for (const auto& p : polyline) {
    if (!p.allFinite()) {
      e.error = "estimated shape has a non-finite point";
      return e;
    }
  }
  e.distances.reserve(markers.size());
  double sum2 = 0.0;
  for (const auto& m : markers) {
    if (!m.allFinite()) {
      e.distances.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    const double d = distance_to_polyline(polyline, m);
    e.distances.push_back(d);
    sum2 += d * d;
    ++e.used;
  }
  if (e.used == 0) {
    e.error = "no finite marker";
    return e;
  }
  e.rms_m = std::sqrt(sum2 / static_cast<double>(e.used));
  e.ok = true;
  return e;
}

}  // namespace ftwire::estimation
