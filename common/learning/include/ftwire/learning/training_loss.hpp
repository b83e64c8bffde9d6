#pragma once
/// @file The training loss of the learned shape models (`ftwire learn train --loss`):
/// - points (default): mean squared difference to the curve points p0..p<m−1> of the recording
///   (normalised), early stopping on the same error of the validation block;
/// - markers: per sample, the mean over its finite markers of the squared distance from the
///   measured marker to the predicted polyline (the m points joined by straight segments), the
///   square of the metric of `ftwire estimate` (estimation::marker_error); early stopping on the
///   median over the validation block of the per-sample marker RMS (mm), what `ftwire estimate`
///   reports. The curve points then only set the output normalisation.
///
/// The distance to the polyline is the exact one: each marker is projected on every segment, the
/// segment parameter clamped to [0, 1], and the minimum over the segments taken (no soft-min: a
/// soft-min is smaller than the true distance by an amount that depends on its temperature and
/// on the number of nearly-closest segments, so its optimum is not the metric's). The minimum of
/// the continuous segment distances is continuous, and differentiable wherever the closest segment
/// is unique; its gradient is that of the closest segment's distance. The segment parameter is
/// not differentiated: at an interior closest point the distance is stationary in it, at a
/// clamped one it does not move (envelope theorem), so the gradient is the same.
///
/// Frames and units: the polyline and the markers in one frame (base wire frame), m; the loss in m².
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::learning {

enum class LossKind { kPoints, kMarkers };

/// "points", "markers".
std::string loss_name(LossKind k);

/// Inverse of loss_name; otherwise the one-line error "unknown loss '<name>' (expected: points,
/// markers)".
std::optional<std::string> parse_loss(const std::string& name, LossKind& out);

/// The marker loss of one shape as training evaluates it (the same LibTorch code, in double
/// precision): the mean over the finite markers of the squared distance (m²) from the marker to
/// the polyline `nodes` (m, ≥ 2 nodes); with `gradient`, also ∂loss/∂node (m²/m = m, one Vec3 per
/// node). Non-finite markers are left out. Nothing and a one-line `error` for fewer than 2
/// nodes, a non-finite node, or no finite marker.
std::optional<double> marker_loss(const std::vector<geometry::Vec3>& nodes,
                                  const std::vector<geometry::Vec3>& markers,
                                  std::vector<geometry::Vec3>* gradient, std::string& error);

}  // namespace ftwire::learning
