#include "ftwire/rod/self_intersection.hpp"

#include <algorithm>
#include <cmath>

namespace ftwire::rod {

double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection §5.1.9).
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kEps = 1e-300;
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) return r.norm();
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double den = a * e - b * b;
      s = den > 0.0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

bool self_intersecting(const std::vector<Vec3>& nodes, double ds, double diameter, double min_gap) {
  const int n_seg = static_cast<int>(nodes.size()) - 1;
  if (n_seg < 3 || diameter <= 0.0) return false;
  constexpr int kChunk = 8;
  const int n_chunk = (n_seg + kChunk - 1) / kChunk;
  // Bounding sphere of each chunk of segments: centre at its middle node, radius the largest
  // distance from there to the chunk's nodes.
  std::vector<Vec3> centre(static_cast<std::size_t>(n_chunk));
  std::vector<double> rad(static_cast<std::size_t>(n_chunk));
  for (int c = 0; c < n_chunk; ++c) {
    const int i0 = c * kChunk;
    const int i1 = std::min(n_seg, i0 + kChunk);
    const Vec3 m = nodes[static_cast<std::size_t>((i0 + i1) / 2)];
    double r = 0.0;
    for (int i = i0; i <= i1; ++i) r = std::max(r, (nodes[static_cast<std::size_t>(i)] - m).norm());
    centre[static_cast<std::size_t>(c)] = m;
    rad[static_cast<std::size_t>(c)] = r;
  }
  // Segments i < j have arc gap (j − i − 1)·ds.
  const int min_sep = static_cast<int>(std::ceil(min_gap / ds)) + 1;
  for (int c1 = 0; c1 < n_chunk; ++c1) {
    for (int c2 = c1; c2 < n_chunk; ++c2) {
      const int i0 = c1 * kChunk;
      const int i1 = std::min(n_seg, i0 + kChunk);
      const int j0 = c2 * kChunk;
      const int j1 = std::min(n_seg, j0 + kChunk);
      if (j1 - 1 - i0 < min_sep) continue;  // every pair is adjacent
      const double reach = rad[static_cast<std::size_t>(c1)] + rad[static_cast<std::size_t>(c2)] + diameter;
      if ((centre[static_cast<std::size_t>(c1)] - centre[static_cast<std::size_t>(c2)]).squaredNorm() >
          reach * reach)
        continue;
      for (int i = i0; i < i1; ++i) {
        for (int j = std::max(j0, i + min_sep); j < j1; ++j) {
          const auto& a0 = nodes[static_cast<std::size_t>(i)];
          const auto& a1 = nodes[static_cast<std::size_t>(i + 1)];
          const auto& b0 = nodes[static_cast<std::size_t>(j)];
          const auto& b1 = nodes[static_cast<std::size_t>(j + 1)];
          // Cheap reject: both segments lie within half their length of their midpoints.
          const double reach2 = 0.5 * ((a1 - a0).norm() + (b1 - b0).norm()) + diameter;
          if ((a0 + a1 - b0 - b1).squaredNorm() > 4.0 * reach2 * reach2) continue;
          if (segment_distance(a0, a1, b0, b1) < diameter) return true;
        }
      }
    }
  }
  return false;
}

}  // namespace ftwire::rod
