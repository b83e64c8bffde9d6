#pragma once
/// @file Polylines: points joined by straight segments, in one frame and one length unit.
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::geometry {

/// `m` ≥ 2 points at equal arc length along the polyline `points` (≥ 2 points; any frame, any
/// length unit, kept), the first and last kept exactly; linear interpolation on each segment.
/// Used to bring a shape of any point count to a model's m points (t_k = k·S/(m−1), S the
/// polyline's length). Nothing and a one-line `error` for fewer than 2 points, m < 2, a
/// non-finite point or a polyline of zero length.
std::optional<std::vector<Vec3>> resample_equal_arc(const std::vector<Vec3>& points, int m,
                                                    std::string& error);

}  // namespace ftwire::geometry
