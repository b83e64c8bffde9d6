#include "ftwire/sim/wire.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::sim {

std::optional<std::string> Wire::validate() const {
  std::ostringstream os;
  for (int i = 0; i < 3; ++i) {
    if (!(c(i) > 0.0) || !std::isfinite(c(i))) {
      os << "wire: c" << (i + 1) << " must be > 0 and finite (N·m²), got " << c(i);
      return os.str();
    }
  }
  if (!(L > 0.0) || !std::isfinite(L)) {
    os << "wire: L must be > 0 and finite (m), got " << L;
    return os.str();
  }
  if (!(rho_a >= 0.0) || !std::isfinite(rho_a)) {
    os << "wire: rho_a must be >= 0 and finite (kg/m), got " << rho_a;
    return os.str();
  }
  if (!u_rest.allFinite()) return std::string("wire: u_rest must be finite (1/m)");
  if (!(radius > 0.0) || !std::isfinite(radius) || radius >= 0.1 * L) {
    os << "wire: radius must be > 0 and < L/10 (m), got " << radius;
    return os.str();
  }
  return std::nullopt;
}

double linear_density(double density_kg_m3, double diameter_m) {
  return density_kg_m3 * std::numbers::pi * diameter_m * diameter_m / 4.0;
}

double gravity_number(const Wire& w, double g) { return w.rho_a * g * w.L * w.L * w.L / w.c(1); }

rod::WireParams Wire::params() const {
  rod::WireParams p;
  p.c = c;
  p.L = L;
  p.u_rest = u_rest;
  p.radius = radius;
  return p;
}

rod::ForwardOptions Wire::model_options(const Vec3& gravity_base, int steps) const {
  rod::ForwardOptions o;
  o.points = 2;
  o.self_intersection = false;
  o.load = weight(gravity_base);
  o.steps = steps;
  return o;
}

Vec6 normalise(const Wire& w, const Vec6& a) { return rod::normalise(w.params(), a); }

Vec6 denormalise(const Wire& w, const Vec6& a_hat) { return rod::denormalise(w.params(), a_hat); }

double distance(const Wire& w, const Vec6& a, const Vec6& b) { return rod::distance(w.params(), a, b); }

double pose_residual(const Wire& w, const Pose& reference, const Pose& pose) {
  Vec6 r = geometry::log_se3(reference.inverse() * pose);
  r.tail<3>() /= w.L;
  return r.norm();
}

}  // namespace ftwire::sim
