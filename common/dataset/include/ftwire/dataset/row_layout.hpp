#pragma once
/// @file The columns of a recording's samples.csv: the shared/data layout (`sample`,
/// `tau_x … f_z`, `m<k>_x,y,z`, `p<k>_x,y,z`; sensing/calibration_procedure.hpp reads it, so
/// `ftwire estimate` and `ftwire calibrate --from` take a recording as is) plus what else was on
/// the bus. One row is a flat vector of doubles in header order (NaN = not received / missing).
///
/// Columns, in order (frames: base wire frame unless said; m, N·m, N; times in s since the epoch
/// of the publishers' clock — the simulator's own clock for `ftwire dataset`):
///   sample                          row index (0, 1, …)
///   t_s                             stamp of the row's trigger (the marker frame, or the wire state)
///   tau_x … f_z                     latest WireState.a (calibrated if the sensing pipeline is)
///   state_flags, state_seq, state_t_s   its flags, sequence number and stamp
///   raw_tau_x … raw_f_z, raw_t_s    latest raw wrench, SENSOR frame
///   markers_visible                 markers in the frame as received
///   markers_order                   0 = order unknown (kept as received), 1 = ordered by the source,
///                                   2 = ordered by the marker pipeline
///   m<k>_x,y,z, k < markers         markers base first (NaN = occluded / beyond the frame's count)
///   p<k>_x,y,z, k < poly_points     degree-`poly_degree` polynomial through the ordered markers and
///                                   the base point, resampled at equal arc length (NaN if it failed)
///   b_x,b_y,b_z,b_qw,b_qx,b_qy,b_qz second gripper's wire frame in the base wire frame (ArmState.b)
///   base_… / second_…  (x,y,z,qw,qx,qy,qz)  both grippers' wire frames in the WORLD
///   arm_moving, arm_t_s
///   shape_stable, shape_seq, shape_t_s   latest WireShape (shape_seq = the WireState seq it used)
///   s<k>_x,y,z, k < shape_points    its points;  s<k>_std  their standard deviations (m)
///   extra columns (e.g. the simulator's truth `true_tau_x … true_f_z`)
#include <optional>
#include <string>
#include <vector>

namespace ftwire::dataset {

struct Layout {
  int markers = 11;                ///< marker columns m0..m<markers−1>
  int poly_points = 100;           ///< polynomial columns p0..p<poly_points−1> (0: none)
  int poly_degree = 6;             ///< degree of the marker polynomial (shared/data: 6)
  int shape_points = 100;          ///< WireShape columns (0: none)
  std::vector<std::string> extra;  ///< extra column names, appended last

  /// One line naming the first bad field, nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
  /// Column names in order.
  [[nodiscard]] std::vector<std::string> header() const;
  [[nodiscard]] std::size_t columns() const;

  // Offsets of the column blocks in a row.
  static constexpr std::size_t kSample = 0;
  static constexpr std::size_t kTime = 1;
  static constexpr std::size_t kWrench = 2;      ///< 6 values
  static constexpr std::size_t kStateFlags = 8;  ///< flags, seq, t
  static constexpr std::size_t kRaw = 11;        ///< 6 values, then raw_t_s
  static constexpr std::size_t kMarkersVisible = 18;
  static constexpr std::size_t kMarkersOrder = 19;
  static constexpr std::size_t kMarkers = 20;
  [[nodiscard]] std::size_t poly_offset() const { return kMarkers + 3 * static_cast<std::size_t>(markers); }
  [[nodiscard]] std::size_t arm_offset() const {
    return poly_offset() + 3 * static_cast<std::size_t>(poly_points);
  }
  /// b (7), base (7), second (7), arm_moving, arm_t_s.
  [[nodiscard]] std::size_t shape_offset() const { return arm_offset() + 23; }
  /// shape_stable, shape_seq, shape_t_s, then 3·shape_points coordinates, then shape_points stds.
  [[nodiscard]] std::size_t extra_offset() const {
    return shape_offset() + 3 + 4 * static_cast<std::size_t>(shape_points);
  }
};

}  // namespace ftwire::dataset
