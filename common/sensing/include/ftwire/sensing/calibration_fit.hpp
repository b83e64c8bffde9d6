#pragma once
/// @file Least-squares fit of a linear calibration a ≈ G·w + o (thesis §4.2.1), or a quadratic
/// one a ≈ G·w + Q·m(w) + o (calibration.hpp), from pairs (w: raw wrench in the wire frame, a:
/// model wrench fitted to the shape). Independent of the rod model so it can be tested alone.
///
/// Each output axis i is an independent linear regression in the features (w, and the 21
/// products m(w) for the quadratic fit) plus an offset: 7 or 28 unknowns, solved together as
/// X B = Y with X = [features 1] (N×7 or N×28), Y = [aᵀ] (N×6) by a column-scaled SVD. Refused:
/// fewer pairs than unknowns per axis, a non-finite value, or a rank-deficient X (relative
/// singular value of the column-scaled X below rank_tolerance: e.g. an axis never excited).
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

/// A fit's outcome; Cal is LinearCalibration or QuadraticCalibration.
template <class Cal>
struct FitResult {
  bool ok = false;
  std::string error;                     ///< one line when !ok
  Cal calibration;                       ///< coefficients, residual_rms and samples filled in
  Vec6 residual_rms = Vec6::Zero();      ///< RMS of a − calibration(w) per axis, N·m ×3 then N ×3
  Vec6 uncalibrated_rms = Vec6::Zero();  ///< RMS of a − w per axis (identity calibration)
  double condition = 0.0;                ///< σ_max/σ_min of the column-scaled design matrix
  std::size_t samples = 0;
};
using CalibrationFitResult = FitResult<LinearCalibration>;
using QuadraticFitResult = FitResult<QuadraticCalibration>;

CalibrationFitResult fit_linear_calibration(const std::vector<CalibrationPair>& pairs,
                                            const CalibrationFitOptions& options = {});
/// Needs at least 28 pairs, and wrenches that vary enough for the products to be independent.
QuadraticFitResult fit_quadratic_calibration(const std::vector<CalibrationPair>& pairs,
                                             const CalibrationFitOptions& options = {});

/// k-fold cross-validation of both fits (pairs split by index modulo k): the held-out RMS per
/// axis, and a scale-free score Σ_i (rms_i / spread_i)² with spread_i the RMS of model axis i
/// about its mean. The quadratic fit has 4× the unknowns; with few or noisy pairs it fits noise
/// and extrapolates badly (measured on nitinol-2mm-820: max shape error 48 mm against 24 mm
/// linear, 300 samples), so choose it only when it predicts held-out pairs better.
struct CalibrationCrossValidation {
  bool ok = false;
  std::string error;  ///< one line when !ok (a fold's fit failed)
  int folds = 0;
  Vec6 linear_rms = Vec6::Zero();     ///< held-out RMS per axis, N·m ×3 then N ×3
  Vec6 quadratic_rms = Vec6::Zero();  ///< idem, quadratic fit
  double linear_score = 0.0;
  double quadratic_score = 0.0;
  /// Quadratic only when its score is below `margin` × the linear one (a tie keeps the simpler model).
  [[nodiscard]] bool prefer_quadratic(double margin = 0.8) const {
    return ok && quadratic_score < margin * linear_score;
  }
};
CalibrationCrossValidation cross_validate_calibration(const std::vector<CalibrationPair>& pairs,
                                                      int folds = 5,
                                                      const CalibrationFitOptions& options = {});

}  // namespace ftwire::sensing
