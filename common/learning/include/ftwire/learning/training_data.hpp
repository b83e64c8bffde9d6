#pragma once
/// @file Training data of the learned shape models from a recording in the shared/data layout
/// (`ftwire learn train`): per sample the input a = calibration(w) (the recorded wrench w,
/// N·m and N, base wire frame), the target centreline `p0..p<m−1>` (m points at equal arc
/// length along the curve fitted to the markers, m, base wire frame), the markers (for the
/// validation error) and, for the hybrid, the physics shape of a (precomputed once here). For Λ
/// (`--model lambda`) the target is instead the second gripper's pose b, from the arm-state columns
/// `b_x, b_y, b_z, b_qw, b_qx, b_qy, b_qz` (dataset/row_layout.hpp: the second gripper's wire
/// frame in the base wire frame, m and a unit quaternion w, x, y, z) or the simulator's truth
/// `true_b_*` — columns that `ftwire record` / `ftwire dataset` write and shared/data lacks.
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

/// The gripper pose columns `<prefix>_x, _y, _z, _qw, _qx, _qy, _qz` of `path` (prefix "b": the
/// arm state; "true_b": the simulator's truth): sample index → pose (translation m; the
/// quaternion normalised; a NaN cell or a quaternion norm outside (0.5, 1.5) gives a non-finite pose). A
/// one-line error for a missing file, a missing pose column (naming it: a recording without the arm state
/// cannot train Λ), a torn row or a cell that is not a number.
std::optional<std::string> read_gripper_poses(const std::string& path, const std::string& prefix,
                                              std::map<std::int64_t, geometry::Pose>& out);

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

/// The Λ training set of the samples of `csv` in `range`: a = calibration(w) as in
/// build_training_set, the target poses from read_gripper_poses(csv, pose_prefix) in
/// TrainingSet::poses (shapes, physics and markers stay empty). Samples with a non-finite a or
/// pose are skipped and named in `info`. A one-line error for an unreadable file, missing pose
/// columns, or when no sample is left.
std::optional<std::string> build_pose_training_set(const std::string& csv,
                                                   const estimation::SampleRanges& range,
                                                   const sensing::Calibration* calibration,
                                                   const std::string& pose_prefix, TrainingSet& out,
                                                   TrainingSetInfo& info);

/// FNV-1a 64-bit hash (hex) of a file's bytes (the calibration file recorded with a model);
/// nothing if the file cannot be read.
std::optional<std::string> hash_file(const std::string& path);

/// A model's input is the wrench calibrated as in training: checks that `calibration` (a
/// calibration file path, "" for none) is the one recorded in the model's metadata (by content
/// hash, hash_file). A one-line error (naming the option --calibration) otherwise.
std::optional<std::string> check_calibration(const nlohmann::json& meta, const std::string& calibration);

}  // namespace ftwire::learning
