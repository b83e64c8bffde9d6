#include "ftwire/control/step_limits.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace ftwire::control
