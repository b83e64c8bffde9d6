#pragma once
/// @file Private to ftwire::learning (includes LibTorch): the batched Gram–Schmidt map of the 6-D
/// rotation representation (rotation_6d.hpp) and the rotation loss of the Λ model.
#include <torch/torch.h>

namespace ftwire::learning::detail {

/// (B, 6) = (c1, c2) per row → (B, 3, 3) rotation matrices with columns r1, r2, r3 (the r of
/// rotation_6d.hpp). The norms are clamped below at `min_norm`, so any input gives a finite
/// output (a proper rotation wherever the norms exceed it). Differentiable.
inline torch::Tensor gram_schmidt(const torch::Tensor& six, double min_norm) {
  const torch::Tensor c1 = six.slice(1, 0, 3);
  const torch::Tensor c2 = six.slice(1, 3, 6);
  const torch::Tensor r1 = c1 / c1.norm(2, 1, true).clamp_min(min_norm);
  const torch::Tensor u2 = c2 - (r1 * c2).sum(1, true) * r1;
  const torch::Tensor r2 = u2 / u2.norm(2, 1, true).clamp_min(min_norm);
  const torch::Tensor r3 = torch::cross(r1, r2, 1);
  return torch::stack({r1, r2, r3}, 2);  // columns
}

/// Per sample the squared Frobenius distance |R − R_true|²_F = 4(1 − cos θ) of two (B, 3, 3)
/// rotation batches (θ the geodesic angle; ≈ 2θ² for small θ), (B).
inline torch::Tensor rotation_sq_distance(const torch::Tensor& r, const torch::Tensor& r_true) {
  return (r - r_true).pow(2).sum({1, 2});
}

}  // namespace ftwire::learning::detail
