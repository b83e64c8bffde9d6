#pragma once
/// @file Lie-group helpers for SO(3) and SE(3).
///
/// Twists are ordered **rotation first**: ξ = (ω, v), ω in rad, v in m (DESIGN.md §3).
/// Perturbations are right (body-frame): T' = T · exp(ξ).
#include "ftwire/geometry/types.hpp"

namespace ftwire::geometry {

/// Skew-symmetric matrix: hat(w) · x = w × x.
Mat3 hat(const Vec3& w);
/// Inverse of hat() (reads the skew part; no check of skew-symmetry).
Vec3 vee(const Mat3& W);

/// Exponential map of so(3): rotation by |w| rad about w/|w|. Accurate near w = 0.
Mat3 exp_so3(const Vec3& w);
/// Logarithm of SO(3), returns w with |w| in [0, π]. Stable near 0 and near π.
Vec3 log_so3(const Mat3& R);

/// Exponential map of se(3) for ξ = (ω, v): T = [[exp(ω̂), V(ω) v], [0, 1]].
Pose exp_se3(const Vec6& xi);
/// Logarithm of SE(3), inverse of exp_se3 (ω, v).
Vec6 log_se3(const Pose& T);

/// Adjoint of T for (ω, v) twists: Ad_T ξ = (R ω, p × R ω + R v).
Mat6 adjoint(const Pose& T);
/// Lie bracket matrix ad_ξ for ξ = (ω, v): [[ω̂, 0], [v̂, ω̂]].
Mat6 ad(const Vec6& xi);

/// Pose from rotation and translation.
Pose make_pose(const Mat3& R, const Vec3& p);
/// Projects a near-rotation matrix back to SO(3) (polar decomposition via SVD).
Mat3 orthonormalize(const Mat3& R);

/// Geodesic distance split in rotation (rad) and translation (m) parts.
struct PoseError {
  double rotation_rad = 0.0;
  double translation_m = 0.0;
};
/// Error of `measured` relative to `reference`: log(reference⁻¹ · measured).
PoseError pose_error(const Pose& reference, const Pose& measured);

}  // namespace ftwire::geometry
