#pragma once
/// @file The normalised metric on A-space shared by planning, control and tests.
///
/// Torques are scaled by L/c2 and forces by L²/c2, so the dimensionless wrench â has O(1)
/// entries for shapes bent by O(1) radians.
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Dimensionless wrench: â = (τ·L/c2, f·L²/c2).
Vec6 normalise(const WireParams& p, const Vec6& a);
/// Inverse of normalise().
Vec6 denormalise(const WireParams& p, const Vec6& a_hat);
/// Euclidean distance between normalise(a) and normalise(b).
double distance(const WireParams& p, const Vec6& a, const Vec6& b);

}  // namespace ftwire::rod
