#pragma once
/// @file Least-squares fit of a linear calibration a ≈ G·w + o (thesis §4.2.1) from pairs
/// (w: raw wrench in the wire frame, a: model wrench fitted to the shape). Independent of the
/// rod model so it can be tested alone.
///
/// Each output axis i is an independent linear regression a_i = G_i· w + o_i with 7 unknowns,
/// solved together as X B = Y with X = [wᵀ 1] (N×7), Y = [aᵀ] (N×6) by a column-scaled
/// SVD. Refused: fewer than 7 pairs (per axis: fewer equations than unknowns), a non-finite
/// value, or a rank-deficient X (relative singular value of the column-scaled X below
/// rank_tolerance: e.g. an axis never excited).
#include <string>
#include <vector>

#include "ftwire/sensing/calibration.hpp"

namespace ftwire::sensing {

struct CalibrationPair {
  Vec6 raw;    ///< sensor wrench after tare, gravity compensation and frame transform, wire frame
  Vec6 model;  ///< model wrench a for the same shape (rod::fit_shape), wire frame
};

struct CalibrationFitOptions {
  double rank_tolerance = 1e-8;  ///< on σ_min/σ_max of the column-scaled design matrix
};

struct CalibrationFitResult {
  bool ok = false;
  std::string error;                     ///< one line when !ok
  LinearCalibration calibration;         ///< gain, offset, residual_rms and samples filled in
  Vec6 residual_rms = Vec6::Zero();      ///< RMS of a − (G w + o) per axis, N·m ×3 then N ×3
  Vec6 uncalibrated_rms = Vec6::Zero();  ///< RMS of a − w per axis (identity calibration)
  double condition = 0.0;                ///< σ_max/σ_min of the column-scaled design matrix
  std::size_t samples = 0;
};

CalibrationFitResult fit_linear_calibration(const std::vector<CalibrationPair>& pairs,
                                            const CalibrationFitOptions& options = {});

}  // namespace ftwire::sensing
