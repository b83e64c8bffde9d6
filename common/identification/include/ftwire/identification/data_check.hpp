#pragma once
/// @file Degenerate-data detection, run before any optimisation.
#include <span>
#include <string>

#include "ftwire/identification/sample.hpp"
#include "ftwire/identification/status.hpp"

namespace ftwire::identification {

struct DataCheckOptions {
  int min_samples = 3;         ///< fewer → kTooFewSamples
  int min_distinct_poses = 3;  ///< fewer distinct b̃ → kSinglePose
  /// Two poses are distinct when ‖(ω, v/ℓ)‖ of log(b̃_i⁻¹ b̃_j) exceeds this (dimensionless;
  /// 2e-3 ≈ 0.1° or 1.6 mm at ℓ = 0.8 m, a few times typical arm-encoder noise).
  double min_pose_separation = 2e-3;
};

struct DataCheck {
  Status status = Status::kOk;
  std::string message;  ///< one line, empty when kOk
  int samples = 0;
  int distinct_poses = 0;  ///< greedy count of mutually distinct b̃ (see DataCheckOptions)
};

/// Checks that the samples can determine η at all: every sample valid (else kInvalidSample,
/// naming the first bad index), at least min_samples samples, at least min_distinct_poses
/// distinct poses. ℓ (m) is the rotation/translation weighting of cost.hpp.
DataCheck check_samples(std::span<const Sample> samples, const DataCheckOptions& opt, double length_scale_m);

}  // namespace ftwire::identification
