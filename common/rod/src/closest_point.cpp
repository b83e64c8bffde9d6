#include "ftwire/rod/closest_point.hpp"

#include <algorithm>
#include <limits>

namespace ftwire::rod {

ClosestPoint closest_point(const std::vector<Vec3>& nodes, const Vec3& x, int first_segment) {
  ClosestPoint best;
  best.distance2 = std::numeric_limits<double>::infinity();
  const int n_seg = static_cast<int>(nodes.size()) - 1;
  for (int i = std::max(0, first_segment); i < n_seg; ++i) {
    const Vec3& a = nodes[static_cast<std::size_t>(i)];
    const Vec3 d = nodes[static_cast<std::size_t>(i + 1)] - a;
    const double dd = d.squaredNorm();
    const double s = dd > 0.0 ? std::clamp(d.dot(x - a) / dd, 0.0, 1.0) : 0.0;
    const Vec3 q = a + s * d;
    const double d2 = (x - q).squaredNorm();
    if (d2 < best.distance2) {
      best = {i, s, q, d2};
    }
  }
  return best;
}

}  // namespace ftwire::rod
