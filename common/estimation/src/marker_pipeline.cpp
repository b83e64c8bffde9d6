#include "ftwire/estimation/marker_pipeline.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

namespace ftwire::estimation {
namespace {

/// Legendre polynomials P_0..P_h at x ∈ [−1, 1] (Bonnet's recursion).
Eigen::VectorXd legendre(double x, int h) {
  Eigen::VectorXd p(h + 1);
  p(0) = 1.0;
  if (h >= 1) p(1) = x;
  for (int n = 1; n < h; ++n) p(n + 1) = ((2.0 * n + 1.0) * x * p(n) - n * p(n - 1)) / (n + 1.0);
  return p;
}

}  // namespace

MarkerOrder order_markers(const std::vector<geometry::Vec3>& markers, const MarkerOrderOptions& o) {
  MarkerOrder r;
  std::vector<int> left;
  for (std::size_t i = 0; i < markers.size(); ++i)
    if (markers[i].allFinite()) left.push_back(static_cast<int>(i));
  if (left.size() < 2) {
    r.error = "cannot order markers: " + std::to_string(left.size()) + " finite marker(s)";
    return r;
  }
  auto at = [&](int i) -> const geometry::Vec3& { return markers[static_cast<std::size_t>(i)]; };
  auto nearest = [&](const geometry::Vec3& from) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < left.size(); ++k)
      if ((at(left[k]) - from).squaredNorm() < (at(left[best]) - from).squaredNorm()) best = k;
    return best;
  };
  std::size_t k = nearest(geometry::Vec3::Zero());
  if (at(left[k]).norm() > o.base_radius_m) {
    r.error = "cannot order markers: none within " + std::to_string(o.base_radius_m) + " m of the base";
    return r;
  }
  r.order.push_back(left[k]);
  left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
  geometry::Vec3 previous_step = geometry::Vec3::Zero();
  const double cos_max = std::cos(o.max_turn_rad);
  while (!left.empty()) {
    const geometry::Vec3& here = at(r.order.back());
    // The nearest remaining marker that keeps the spacing constraint.
    double best_d2 = std::numeric_limits<double>::infinity();
    std::size_t best = left.size();
    for (std::size_t c = 0; c < left.size(); ++c) {
      const geometry::Vec3 step = at(left[c]) - here;
      const double d2 = step.squaredNorm();
      if (d2 > o.max_spacing_m * o.max_spacing_m || d2 >= best_d2) continue;
      if (previous_step.squaredNorm() > 0.0 && d2 > 0.0 &&
          step.dot(previous_step) < cos_max * std::sqrt(d2) * previous_step.norm())
        continue;
      best_d2 = d2;
      best = c;
    }
    if (best == left.size()) {
      r.error = "cannot order markers: no marker within " + std::to_string(o.max_spacing_m) + " m after " +
                std::to_string(r.order.size()) + " ordered (gap, occlusion or fold)";
      r.order.clear();
      return r;
    }
    previous_step = at(left[best]) - here;
    r.order.push_back(left[best]);
    left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
  }
  r.ok = true;
  return r;
}

geometry::Vec3 MarkerPolynomial::operator()(double u) const {
  return coefficients * legendre(2.0 * u - 1.0, degree);
}

MarkerPolynomial fit_marker_polynomial(const std::vector<geometry::Vec3>& points, int degree,
                                       bool anchor_base) {
  MarkerPolynomial c;
  std::vector<geometry::Vec3> pts;
  if (anchor_base) pts.emplace_back(geometry::Vec3::Zero());
  pts.insert(pts.end(), points.begin(), points.end());
  if (degree < 1 || static_cast<int>(pts.size()) < degree + 1) {
    c.error = "polynomial fit: degree " + std::to_string(degree) + " needs at least " +
              std::to_string(degree + 1) + " points (have " + std::to_string(pts.size()) + ")";
    return c;
  }
  for (const auto& p : pts) {
    if (!p.allFinite()) {
      c.error = "polynomial fit: points must be finite";
      return c;
    }
  }
  std::vector<double> u(pts.size(), 0.0);
  for (std::size_t k = 1; k < pts.size(); ++k) u[k] = u[k - 1] + (pts[k] - pts[k - 1]).norm();
  if (!(u.back() > 0.0)) {
    c.error = "polynomial fit: the points do not span a curve";
    return c;
  }
  for (double& x : u) x /= u.back();
  const auto n = static_cast<Eigen::Index>(pts.size());
  Eigen::MatrixXd A(n, degree + 1);
  Eigen::MatrixXd Y(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    A.row(k) = legendre(2.0 * u[static_cast<std::size_t>(k)] - 1.0, degree).transpose();
    Y.row(k) = pts[static_cast<std::size_t>(k)].transpose();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < degree + 1) {
    c.error = "polynomial fit: rank deficient (repeated points)";
    return c;
  }
  c.coefficients = qr.solve(Y).transpose();
  c.degree = degree;
  c.rms_m = std::sqrt((A * c.coefficients.transpose() - Y).rowwise().squaredNorm().mean());
  c.ok = c.coefficients.allFinite();
  if (!c.ok) c.error = "polynomial fit: not finite";
  return c;
}

std::vector<geometry::Vec3> resample_equal_arc(const MarkerPolynomial& curve, int m, int grid) {
  std::vector<geometry::Vec3> out;
  if (!curve.ok || m < 2 || grid < 2) return out;
  std::vector<geometry::Vec3> x(static_cast<std::size_t>(grid) + 1);
  std::vector<double> s(x.size(), 0.0);
  for (int i = 0; i <= grid; ++i) x[static_cast<std::size_t>(i)] = curve(static_cast<double>(i) / grid);
  for (std::size_t i = 1; i < x.size(); ++i) s[i] = s[i - 1] + (x[i] - x[i - 1]).norm();
  std::size_t j = 0;
  for (int k = 0; k < m; ++k) {
    const double target = s.back() * k / (m - 1);
    while (j + 2 < s.size() && s[j + 1] < target) ++j;
    const double seg = s[j + 1] - s[j];
    const double f = seg > 0.0 ? std::clamp((target - s[j]) / seg, 0.0, 1.0) : 0.0;
    out.emplace_back(x[j] + f * (x[j + 1] - x[j]));
  }
  return out;
}

}  // namespace ftwire::estimation
