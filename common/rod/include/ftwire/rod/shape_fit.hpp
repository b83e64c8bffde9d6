#pragma once
/// @file Shape fit (thesis eq. 4.8): a minimising Σ‖p_k − x_k(a)‖², x_k the closest point
/// of the wire to marker k. Levenberg–Marquardt on the model's own sensitivities plus a
/// seeded global stage for cold starts.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/rod/forward.hpp"

namespace ftwire::rod {

struct FitOptions {
  bool ordered = false;          ///< markers given in order along the wire (base first)
  std::optional<Vec6> seed;      ///< warm start; none = global stage
  std::uint64_t random_seed = 1; ///< global stage is deterministic under this seed
  int max_iterations = 100;
};

struct FitResult {
  bool ok = false;
  std::string error;
  Vec6 a = Vec6::Zero();
  double rms = 0.0;      ///< RMS marker-to-wire distance, m
  int iterations = 0;
  double seconds = 0.0;  ///< wall time of the fit
};

FitResult fit_shape(const WireParams& p, const std::vector<Vec3>& markers, const FitOptions& opt = {});

}  // namespace ftwire::rod
