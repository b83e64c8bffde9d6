#pragma once
/// @file Raw motion-capture markers → ordered markers → parametric polynomial → m points at equal
/// arc length (thesis chapter 5; the `p0..p99` columns of shared/data). Issue #14, item 5.
///
/// Frames and units: markers and outputs in the base gripper's wire frame (origin at the wire's
/// base point), metres.
///
/// 1. order_markers(): mocap delivers markers unordered and sometimes occluded. Start from the
///    finite marker nearest the base point (it must lie within `base_radius_m` of it), then take
///    the nearest remaining marker, repeatedly, under a spacing constraint: each step at most
///    `max_spacing_m` long, and (from the second step on) turning by less than `max_turn_rad` from
///    the previous step (a wire does not fold back between neighbouring markers). A frame in
///    which no marker satisfies this while markers remain is refused: it cannot be ordered.
/// 2. fit_marker_polynomial(): x(u) = Σ_{i≤h} c_i P_i(2u − 1) per coordinate (Legendre basis,
///    least squares), u the cumulative chord length of the ordered markers divided by its total
///    (u = 0 at the first marker), optionally with the base point as an extra point at u = 0.
///    Needs at least h + 1 points.
/// 3. resample_equal_arc(): m points of the polynomial at equal arc length from u = 0 to 1 (the arc
///    length integrated on a fine grid and inverted by linear interpolation).
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::estimation {

struct MarkerOrderOptions {
  double base_radius_m = 0.12;  ///< the first marker lies within this distance of the base point, m
  double max_spacing_m = 0.3;   ///< longest allowed step between consecutive markers, m (0.82 m wire, 11
                                ///< markers: two neighbours occluded leave a 0.25 m step)
  double max_turn_rad = 1.6;    ///< largest angle between consecutive steps, rad
};

struct MarkerOrder {
  bool ok = false;
  std::string error;       ///< one line when !ok (the frame cannot be ordered)
  std::vector<int> order;  ///< indices into the input, base first (finite markers only)
};

/// Orders `markers` (base wire frame, m; non-finite ones = occluded, skipped). Never throws.
MarkerOrder order_markers(const std::vector<geometry::Vec3>& markers, const MarkerOrderOptions& options = {});

/// A parametric polynomial curve x(u), u ∈ [0, 1], in the markers' frame (m).
struct MarkerPolynomial {
  bool ok = false;
  std::string error;              ///< one line when !ok
  int degree = 0;                 ///< h
  Eigen::Matrix3Xd coefficients;  ///< 3 × (h + 1), Legendre coefficients, m
  double rms_m = 0.0;             ///< RMS distance from the fitted points to x(u_k), m
  [[nodiscard]] geometry::Vec3 operator()(double u) const;  ///< point at u (m)
};

/// Least-squares fit of degree `degree` ≥ 1 to ordered, finite `points` (m); with
/// `anchor_base` the base point (origin) is prepended at u = 0.
MarkerPolynomial fit_marker_polynomial(const std::vector<geometry::Vec3>& points, int degree,
                                       bool anchor_base);

/// `m` ≥ 2 points of `curve` at equal arc length over u ∈ [0, 1] (`grid` integration intervals).
std::vector<geometry::Vec3> resample_equal_arc(const MarkerPolynomial& curve, int m, int grid = 4000);

}  // namespace ftwire::estimation
