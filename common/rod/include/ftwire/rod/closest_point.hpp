#pragma once
/// @file Closest point of a polyline (the sampled centreline) to a point.
#include <vector>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

struct ClosestPoint {
  int segment = 0;            ///< index i of segment [nodes[i], nodes[i+1]]
  double fraction = 0.0;      ///< position along the segment in [0, 1]
  Vec3 point = Vec3::Zero();  ///< the closest point, m
  double distance2 = 0.0;     ///< squared distance, m²
};

/// Closest point of the polyline nodes[first..] to x (nodes.size() ≥ 2, first ≤ size − 2).
ClosestPoint closest_point(const std::vector<Vec3>& nodes, const Vec3& x, int first_segment = 0);

}  // namespace ftwire::rod
