#include "ftwire/rod/wire_params.hpp"

#include <cmath>

namespace ftwire::rod {

std::optional<std::string> WireParams::validate() const {
  if (!c.allFinite() || !(c.minCoeff() > 0.0)) return "stiffness c must be finite and > 0 (N·m²)";
  if (!std::isfinite(L) || !(L > 0.0)) return "length L must be finite and > 0 (m)";
  if (!u_rest.allFinite()) return "rest curvature must be finite (1/m)";
  if (!std::isfinite(radius) || radius < 0.0 || radius >= L) return "radius must be finite, >= 0 and < L (m)";
  return std::nullopt;
}

}  // namespace ftwire::rod
