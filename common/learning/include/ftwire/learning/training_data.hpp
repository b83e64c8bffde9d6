#pragma once
/// @file Training data of the learned shape models from a recording in the shared/data layout
/// (`ftwire learn train`): per sample the input a = calibration(w) (the recorded wrench w,
/// N·m and N, base wire frame), the target centreline `p0..p<m−1>` (m points at equal arc
/// length along the curve fitted to the markers, m, base wire frame), the markers (for the
/// validation error) and, for the hybrid, the physics shape of a (precomputed once here).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/sensing/calibration.hpp"

namespace ftwire::learning {

/// Reads the `sample` column and the curve points p<k>_x, p<k>_y, p<k>_z (k = 0, 1, … while
/// present) of `path`: sample index → points (m). A one-line error (file, line, column) for a
/// missing file, no p columns, a torn row or a cell that is not a number.
std::optional<std::string> read_curve_points(const std::string& path,
                                             std::map<std::int64_t, std::vector<Vec3>>& out);

/// What build_training_set used and left out.
struct TrainingSetInfo {
  std::vector<std::int64_t> samples;  ///< sample indices kept, in order
  std::vector<std::string> skipped;   ///< "sample <i>: why" for samples left out
};

/// The training set of the samples of `csv` in `range` (in recording order): a = calibration(w)
/// (`calibration` may be null: a = w), targets from read_curve_points, markers of the recording;
/// with `physics` (the hybrid) also physics->estimate(a) at the targets' point count (the
/// backend's options must give that many points). Samples with a non-finite a or target, or
/// whose physics shape fails, are skipped and named in `info`. A one-line error for an unreadable
/// file or when no sample is left.
std::optional<std::string> build_training_set(const std::string& csv, const estimation::SampleRanges& range,
                                              const sensing::Calibration* calibration,
                                              estimation::ShapeBackend* physics, TrainingSet& out,
                                              TrainingSetInfo& info);

/// FNV-1a 64-bit hash (hex) of a file's bytes (the calibration file recorded with a model);
/// nothing if the file cannot be read.
std::optional<std::string> hash_file(const std::string& path);

}  // namespace ftwire::learning
