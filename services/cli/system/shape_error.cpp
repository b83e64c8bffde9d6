#include "system/shape_error.hpp"

#include <cmath>
#include <stdexcept>

#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/rod/forward.hpp"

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
  estimation::ShapeOptions o;
  o.points = std::max(2, points);
  o.stability = false;
  o.line_density_kg_m = rho_a;
  o.gravity_base = g_base;
  std::vector<Point3> out;
  try {
    estimation::LoadedBackend backend(p, o);
    const estimation::ShapeEstimate e = backend.estimate(a);
    if (!e.ok) return out;
    out.reserve(e.points.size());
    for (const auto& q : e.points) out.push_back({q.x(), q.y(), q.z()});
  } catch (const std::invalid_argument&) {
    out.clear();  // invalid parameters: no shape (documented: empty)
  }
  return out;
}

}  // namespace ftwire::cli::system
