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
  bool ordered = false;           ///< markers given in order along the wire (base first)
  std::optional<Vec6> seed;       ///< warm start; none = global stage
  std::uint64_t random_seed = 1;  ///< global stage is deterministic under this seed
  int max_iterations = 100;       ///< Levenberg–Marquardt iterations of the final refinement
  int global_samples = 1200;      ///< candidates of the global stage (scrambled Halton points in â)
  int global_starts = 6;          ///< best candidates refined by a short LM before the final one
  double max_torque_hat = 12.0;   ///< global-stage box: |τ̃_i| ≤ this (τ̃ = τ L / c2)
  double max_force_hat = 60.0;    ///< global-stage box: |f̃_i| ≤ this (f̃ = f L² / c2)
  double fallback_rms = 0.005;    ///< a result above this RMS (m) is redone: warm → cold,
                                  ///< cold → 4× larger global stage (at most `escalations` times)
  int escalations = 1;
  int points = 81;  ///< model points along the wire used for the closest points
};

struct FitResult {
  bool ok = false;
  std::string error;
  Vec6 a = Vec6::Zero();
  double rms = 0.0;  ///< RMS marker-to-wire distance, m
  int iterations = 0;
  double seconds = 0.0;           ///< wall time of the fit
  std::vector<double> distances;  ///< per-marker distance to the fitted wire, m
};

/// RMS distance (m) from each marker to the closest point of the model wire for wrench a
/// (the thesis's shape error metric), with the same closest-point rule as fit_shape().
double marker_rms(const WireParams& p, const Vec6& a, const std::vector<Vec3>& markers, bool ordered,
                  std::vector<double>* distances = nullptr);

FitResult fit_shape(const WireParams& p, const std::vector<Vec3>& markers, const FitOptions& opt = {});

}  // namespace ftwire::rod
