#include "ftwire/control/step_limits.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::control {

double limit_scale(const Vec6& twist, const StepLimits& limits) {
  if (!(limits.max_rotation > 0.0) || !(limits.max_translation > 0.0) ||
      !std::isfinite(limits.max_rotation) || !std::isfinite(limits.max_translation) || !twist.allFinite()) {
    return 0.0;
  }
  const double w = twist.head<3>().norm();
  const double v = twist.tail<3>().norm();
  double s = 1.0;
  if (w > limits.max_rotation) s = std::min(s, limits.max_rotation / w);
  if (v > limits.max_translation) s = std::min(s, limits.max_translation / v);
  return s;
}

Vec6 limit_twist(const Vec6& twist, const StepLimits& limits) { return limit_scale(twist, limits) * twist; }

double reach_scale(const Pose& b, const Vec6& twist, double reach_m) {
  if (!b.matrix().allFinite() || !twist.allFinite() || !std::isfinite(reach_m) || !(reach_m > 0.0)) {
    return 0.0;
  }
  const double bound = std::max(reach_m, b.translation().norm());
  auto within = [&](double s) { return (b * geometry::exp_se3(s * twist)).translation().norm() <= bound; };
  if (within(1.0)) return 1.0;
  double lo = 0.0;  // within (s = 0 is b itself)
  double hi = 1.0;  // beyond
  while (hi - lo > 1e-9) {
    const double mid = 0.5 * (lo + hi);
    (within(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace ftwire::control
