#include "ftwire/identification/sample.hpp"

#include <cmath>

namespace ftwire::identification {

std::optional<std::string> validate(const Sample& s) {
  if (!std::isfinite(s.t)) return "non-finite time stamp";
  if (!s.a.allFinite()) return "non-finite wire state";
  if (!s.b.matrix().allFinite()) return "non-finite pose";
  const Mat3 R = s.b.linear();
  if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-6 || R.determinant() < 0.0) {
    return "pose rotation is not a rotation matrix";
  }
  if (s.gravity_base && !s.gravity_base->allFinite()) return "non-finite gravity";
  return std::nullopt;
}

}  // namespace ftwire::identification
