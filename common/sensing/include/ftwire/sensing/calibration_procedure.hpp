#pragma once
/// @file Calibration procedure (thesis §4.2.1), rod-independent part: recorded samples
/// (raw wire-frame wrench + marker positions) → pairs (raw, model wrench) through a
/// shape-fit callback → fit_linear_calibration(). The callback is rod::fit_shape in
/// production (rod_model_wrench.hpp, built when common/rod links) and a synthetic model in
/// the tests.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sensing/calibration_fit.hpp"

namespace ftwire::sensing {

/// One recorded configuration of the wire.
struct CalibrationRecord {
  std::int64_t index = 0;     ///< sample index / time in the recording
  Vec6 raw = Vec6::Zero();    ///< sensor wrench in the WIRE frame (pipeline without calibration), N·m, N
  std::vector<Vec3> markers;  ///< marker positions in the base gripper's wire frame, m (NaN = missing)
  /// WireState flags of the wrench (a recording's `state_flags` column; 0 when the file has none
  /// or the cell is nan). Bits as WireState_Constants (estimation/wire_state_flags.hpp).
  std::uint32_t state_flags = 0;
};

/// Result of fitting the model's shape to one marker set.
struct ModelFit {
  bool ok = false;
  std::string error;
  Vec6 a = Vec6::Zero();  ///< model wrench, N·m and N, wire frame
  double rms_m = 0.0;     ///< marker-to-shape RMS, m
};

/// Shape fit: markers (m, wire frame) and an optional warm start → model wrench.
using ModelWrenchFn =
    std::function<ModelFit(const std::vector<Vec3>& markers, const std::optional<Vec6>& seed)>;

struct PairBuildOptions {
  double max_fit_rms_m = 0.005;  ///< fits worse than this are rejected (local minima), m
  enum class Seed { kNone, kRaw, kPrevious } seed = Seed::kRaw;  ///< warm start of each fit
  std::size_t min_markers = 4;   ///< non-finite markers are dropped; fewer left → rejected
  std::size_t max_reasons = 10;  ///< rejection messages kept
};

struct PairBuildResult {
  std::vector<CalibrationPair> pairs;
  std::size_t rejected = 0;
  std::vector<std::string> reasons;  ///< first max_reasons rejections, "record <index>: why"
};

PairBuildResult build_calibration_pairs(const std::vector<CalibrationRecord>& records,
                                        const ModelWrenchFn& fit, const PairBuildOptions& options = {});

/// Reads a recording in the CSV layout of shared/data/*/samples.csv: a header row with
/// `tau_x,tau_y,tau_z,f_x,f_y,f_z` and `m<k>_x,m<k>_y,m<k>_z` columns (other columns ignored,
/// optional `sample` column used as index, optional `state_flags` into state_flags). Every row must have the
/// header's column count and end with a line end (a torn row, e.g. the last one of a recorder killed while
/// writing it, is refused); a cell may be NaN (missing), never infinite. Returns a one-line error (file,
/// line, column).
std::optional<std::string> read_calibration_csv(const std::string& path, std::vector<CalibrationRecord>& out);

}  // namespace ftwire::sensing
