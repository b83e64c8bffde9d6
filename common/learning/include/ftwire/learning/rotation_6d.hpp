#pragma once
/// @file The 6-D rotation representation of the Λ model (Zhou et al. 2019, "On the continuity of
/// rotation representations in neural networks"): two 3-vectors (c1, c2) mapped to a rotation
/// matrix by Gram–Schmidt,
///   r1 = c1 / |c1|,  r2 = (c2 − (r1·c2) r1) / |c2 − (r1·c2) r1|,  r3 = r1 × r2,  R = [r1 r2 r3],
/// a continuous, surjective map onto SO(3) (every R is the image of its own first two columns).
/// The functions here evaluate the same LibTorch code training uses (src/gram_schmidt.hpp), in
/// double precision; this header is LibTorch-free.
///
/// Frames and units: dimensionless; R maps coordinates of the rotated frame (the second gripper's
/// wire frame, for Λ) to the reference frame (the base wire frame).
#include <optional>

#include "ftwire/geometry/types.hpp"

namespace ftwire::learning {

/// Smallest |c1| and |c2 − (r1·c2) r1| accepted by rotation_from_6d (dimensionless). Training
/// clamps the norms at this value instead, so the map stays defined for any network output.
inline constexpr double kGramSchmidtMinNorm = 1e-9;

/// Gram–Schmidt of (c1, c2): a proper rotation (RᵀR = I, det R = +1). Nothing for non-finite
/// input, |c1| < kGramSchmidtMinNorm, or c2 (nearly) parallel to c1.
std::optional<geometry::Mat3> rotation_from_6d(const geometry::Vec3& c1, const geometry::Vec3& c2);

/// The 6-D representation of R: its first two columns (c1, c2) stacked; rotation_from_6d of it
/// gives R back for any rotation R.
geometry::Vec6 rotation_to_6d(const geometry::Mat3& r);

/// Geodesic angle θ between two rotations, degrees in [0, 180]: the angle of AᵀB, from
/// cos θ = (tr(AᵀB) − 1)/2 and sin θ = |vee(AᵀB − BᵀA)|/2 (atan2: accurate at small angles).
double rotation_angle_deg(const geometry::Mat3& a, const geometry::Mat3& b);

}  // namespace ftwire::learning
