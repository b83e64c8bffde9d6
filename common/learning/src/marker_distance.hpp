#pragma once
/// @file Private to ftwire::learning (includes LibTorch): the differentiable squared distance from
/// markers to polylines, batched, behind the `markers` training loss (training_loss.hpp describes
/// the choice: exact distance, clamped segment parameter, hard minimum over the segments).
#include <torch/torch.h>

namespace ftwire::learning::detail {

/// Per sample, the mean over its markers (weighted by `mask`) of the squared distance from each
/// marker to the polyline.
/// - `nodes` (B, m, 3), m ≥ 2: the polyline nodes (any length unit u, one frame with the markers);
/// - `markers` (B, K, 3): marker positions (u); entries with mask 0 may hold any finite value;
/// - `mask` (B, K): 1 for a marker that counts, 0 for a missing one.
/// Returns (B) in u²; a sample without any marker gives 0. Differentiable in `nodes`.
inline torch::Tensor marker_sq_distance(const torch::Tensor& nodes, const torch::Tensor& markers,
                                        const torch::Tensor& mask) {
  const auto m = nodes.size(1);
  const torch::Tensor a = nodes.slice(1, 0, m - 1);               // segment starts (B, S, 3)
  const torch::Tensor d = nodes.slice(1, 1, m) - a;               // segment vectors (B, S, 3)
  const torch::Tensor r = markers.unsqueeze(2) - a.unsqueeze(1);  // marker − start (B, K, S, 3)
  torch::Tensor t;
  {
    // Closest point parameter on each segment, clamped to the segment. Not differentiated: the
    // squared distance is stationary in an interior t and t is constant where clamped, so the
    // gradient is the same. A zero-length segment has r·d = 0: t = 0, the node.
    torch::NoGradGuard g;
    const torch::Tensor dd = (d * d).sum(-1).unsqueeze(1);                     // (B, 1, S)
    t = ((r * d.unsqueeze(1)).sum(-1) / dd.clamp_min(1e-30)).clamp(0.0, 1.0);  // (B, K, S)
  }
  const torch::Tensor e = r - t.unsqueeze(-1) * d.unsqueeze(1);  // closest point → marker (B, K, S, 3)
  const torch::Tensor d2 = std::get<0>((e * e).sum(-1).min(2));  // closest segment (B, K)
  return (d2 * mask).sum(1) / mask.sum(1).clamp_min(1.0);
}

}  // namespace ftwire::learning::detail
