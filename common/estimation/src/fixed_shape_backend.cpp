#include "ftwire/estimation/fixed_shape_backend.hpp"

#include <stdexcept>
#include <utility>

namespace ftwire::estimation {

FixedShapeBackend::FixedShapeBackend(std::vector<Vec3> points, const rod::WireParams& params)
    : points_(std::move(points)) {
  if (points_.size() < 2) throw std::invalid_argument("fixed shape: needs at least 2 points");
  for (const auto& p : points_)
    if (!p.allFinite()) throw std::invalid_argument("fixed shape: a point is not finite");
  if (auto e = set_params(params)) throw std::invalid_argument(*e);
}

std::optional<std::string> FixedShapeBackend::set_params(const rod::WireParams& p) {
  if (auto e = p.validate()) return "wire params: " + *e;
  params_ = p;
  return std::nullopt;
}

ShapeEstimate FixedShapeBackend::estimate(const Vec6& a) {
  ShapeEstimate out;
  if (!a.allFinite()) {
    out.error = "wire state is not finite";
    return out;
  }
  out.ok = true;
  out.points = points_;
  out.tip.translation() = points_.back();
  return out;
}

}  // namespace ftwire::estimation
