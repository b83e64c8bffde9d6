#pragma once
/// @file The result of an identification update.
#include <Eigen/Core>
#include <string>

#include "ftwire/identification/status.hpp"

namespace ftwire::identification {

struct Estimate {
  Status status = Status::kNoUpdate;
  std::string message;  ///< one line explaining a non-kOk status
  /// η = (c1, c2, c3) N·m² and L m. Meaningful only when status == kOk.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double L = 0.0;
  Eigen::Vector3d sigma_c = Eigen::Vector3d::Zero();  ///< standard deviations, N·m²
  double sigma_L = 0.0;                               ///< standard deviation, m
  bool converged = false;                             ///< see ConvergenceOptions for the rule
  double cost = 0.0;                                  ///< ‖r‖² at the estimate (weighted, dimensionless)
  double rms = 0.0;                                   ///< √(‖r‖²/m): RMS weighted residual
  int outliers = 0;        ///< noise weighting on: samples whose whitened residual norm exceeds the Huber δ
  double condition = 0.0;  ///< see Uncertainty::condition
  bool lm_converged = false;
  int lm_iterations = 0;
  int samples = 0;  ///< samples used by this update
  int distinct_poses = 0;
  int update = 0;        ///< 1-based index of the update that produced it
  int reseeded = 0;      ///< particles re-seeded during this update
  double seconds = 0.0;  ///< wall time of this update, s

  /// True iff status is kOk.
  [[nodiscard]] bool ok() const { return status == Status::kOk; }
};

}  // namespace ftwire::identification
