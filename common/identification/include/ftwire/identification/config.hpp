#pragma once
/// @file Everything that configures an Estimator.
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/identification/bounds.hpp"
#include "ftwire/identification/cost.hpp"
#include "ftwire/identification/data_check.hpp"
#include "ftwire/identification/levenberg_marquardt.hpp"
#include "ftwire/identification/pso.hpp"

namespace ftwire::identification {

/// The documented `converged` rule (Estimate::converged). All must hold:
///  1. status is kOk (enough valid, distinct samples; curvature full rank);
///  2. Levenberg–Marquardt stopped on a tolerance, not on its iteration cap;
///  3. every parameter's relative σ (σ_j/η_j, uncertainty.hpp) ≤ max_relative_sigma;
///  4. no parameter lies within bound_margin (fraction of its log-range) of a bound — an
///     estimate pinned to the box is a symptom of a wrong box, not a measurement;
///  5. the previous update also had status kOk and every parameter changed by at most
///     max_relative_change since then (so the first update is never converged: one needs two
///     agreeing updates, e.g. before and after new samples, or two swarm rounds on the same data);
///  6. with the noise weighting on (CostOptions::noise, absolute cost), the data fit as well as
///     the noise allows: at most max_outlier_fraction of the samples have a whitened residual
///     norm above the Huber δ (Estimate::outliers). One bad sample is absorbed by the Huber
///     loss; a fit that most samples contradict (seen live: whitened RMS 3–4 with c1 pinned at
///     2 % of its truth and tiny σ) is not an estimate to drive a robot with, which rules 1–5
///     let through.
struct ConvergenceOptions {
  double max_relative_sigma = 0.02;
  double max_outlier_fraction = 0.2;
  double bound_margin = 1e-3;
  double max_relative_change = 5e-3;
  /// Rule 1 extension: the curvature is treated as rank-deficient (kUnobservable) when the
  /// column-normalised Jacobian's condition number exceeds this.
  double max_condition = 1e7;
};

struct EstimatorConfig {
  Bounds bounds{};
  /// Round wire: c2 = c3 is enforced (one parameter fewer).
  bool round = false;
  CostOptions cost{};
  PsoOptions pso{};
  LmOptions lm{};
  DataCheckOptions data{};
  ConvergenceOptions convergence{};
  /// Seed of the swarm's random generator: same seed and same samples → identical estimates.
  std::uint64_t seed = 1;
  /// Keep at most this many samples (oldest dropped first) so compute per update stays bounded;
  /// 0 = unlimited.
  int max_samples = 60;

  /// Error message for the first invalid field (bounds, swarm size < 2, ...), nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
  /// ℓ of cost.hpp actually used: cost.length_scale_m, or √(L_min·L_max) when that is 0.
  [[nodiscard]] double length_scale() const;
};

}  // namespace ftwire::identification
