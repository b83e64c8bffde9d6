#pragma once
/// @file Self-intersection of the wire: non-adjacent parts closer than the wire's diameter.
#include <vector>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Smallest distance between two segments [p0, p1] and [q0, q1] (m).
double segment_distance(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

/// True if two segments of the polyline `nodes` (consecutive points at uniform arc spacing
/// `ds`, m) whose arc-length gap exceeds `min_gap` (m) are closer than `diameter` (m).
/// Uses bounding spheres over chunks of segments, so the typical cost is O(n).
/// Rule used by forward(): min_gap = π·diameter + 2·ds. For two points of the same wire at
/// arc distance s ≥ π·d the chord is ≥ d for any bend radius ≥ d, so a hit is a real contact.
bool self_intersecting(const std::vector<Vec3>& nodes, double ds, double diameter, double min_gap);

}  // namespace ftwire::rod
