#pragma once
/// @file Distance from measured markers to an estimated centreline: the shape error metric of
/// `ftwire estimate` (thesis §5: RMS over the markers of the distance from each measured marker
/// to the closest point of the estimated shape).
///
/// Frames and units: the polyline nodes and the markers are in one frame (the base gripper's
/// wire frame for every shape backend), metres; distances are metres. The polyline is the
/// centreline sampled at its nodes and joined by straight segments, so the distance is to the
/// closest point on any segment (not to the nearest node); with m nodes on a wire of length L and
/// curvature κ the chord departs from the arc by at most (L/(m−1))²·κ/8 (0.04 mm for m = 200,
/// L = 0.82 m, κ = 20 1/m). No ordering constraint: each marker takes its globally closest point.
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::estimation {

/// Distance (m) from `x` to the polyline `nodes` (≥ 2 nodes; a zero-length segment counts as its
/// node). Infinity for fewer than 2 nodes.
double distance_to_polyline(const std::vector<geometry::Vec3>& nodes, const geometry::Vec3& x);

/// Error of one estimated shape against its measured markers.
struct MarkerError {
  bool ok = false;                ///< false: see error (bad polyline, no finite marker)
  std::string error;              ///< one line when !ok
  double rms_m = 0.0;             ///< sqrt(mean over used markers of distance²), m
  std::vector<double> distances;  ///< per marker, m (NaN for a marker that is not finite)
  std::size_t used = 0;           ///< finite markers that entered the RMS
};

/// RMS over the finite markers (non-finite ones: missing, skipped) of the distance to the
/// polyline. ok = false if the polyline has fewer than 2 nodes or a non-finite node, or if no
/// marker is finite. Never throws.
MarkerError marker_error(const std::vector<geometry::Vec3>& polyline,
                         const std::vector<geometry::Vec3>& markers);

}  // namespace ftwire::estimation
