#include "system/shape_error.hpp"

#include <cmath>

#include "ftwire/rod/forward.hpp"
#include "ftwire/sim/loaded_rod.hpp"

namespace ftwire::cli::system {

double rms_mm(const std::vector<Point3>& a, const std::vector<Point3>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return std::nan("");
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s += std::pow(a[i].x - b[i].x, 2) + std::pow(a[i].y - b[i].y, 2) + std::pow(a[i].z - b[i].z, 2);
  }
  return 1000.0 * std::sqrt(s / static_cast<double>(n));
}

std::vector<Point3> model_shape(const rod::WireParams& p, const geometry::Vec6& a, int points) {
  rod::ForwardOptions fo;
  fo.points = std::max(2, points);
  fo.jacobian = false;
  fo.stability = false;
  const auto f = rod::forward(p, a, fo);
  std::vector<Point3> out;
  if (!f.ok) return out;
  out.reserve(f.points.size());
  for (const auto& q : f.points) out.push_back({q.x(), q.y(), q.z()});
  return out;
}

std::vector<Point3> loaded_model_shape(const rod::WireParams& p, double rho_a, const geometry::Vec3& g_base,
                                       const geometry::Vec6& a, int points) {
  sim::Wire w;
  w.c = p.c;
  w.L = p.L;
  w.rho_a = rho_a;
  w.u_rest = p.u_rest;
  w.radius = p.radius;
  sim::RodOptions o;
  o.points = std::max(2, points);
  o.jacobian = false;
  o.stability = false;
  const sim::RodResult r = sim::integrate_rod(w, g_base, a, o);
  std::vector<Point3> out;
  if (!r.ok) return out;
  out.reserve(r.points.size());
  for (const auto& q : r.points) out.push_back({q.x(), q.y(), q.z()});
  return out;
}

}  // namespace ftwire::cli::system
