#pragma once
/// @file Row assembly: the latest sample of every stream is kept, and each trigger (a marker
/// frame by default: the shared/data layout has one row per marker set; or each wire state)
/// makes one row of the layout (row_layout.hpp) from them. Unordered markers are ordered by the
/// marker pipeline (estimation/marker_pipeline.hpp); a frame that cannot be ordered keeps its
/// markers as received (markers_order = 0), so nothing is lost. Not thread-safe: the caller
/// serialises (the recorder holds one mutex over all callbacks).
#include <cstdint>
#include <optional>
#include <vector>

#include "ftwire/dataset/bus_samples.hpp"
#include "ftwire/dataset/row_layout.hpp"
#include "ftwire/estimation/marker_pipeline.hpp"

namespace ftwire::dataset {

enum class Trigger { kMarkers, kWireState };

/// Counters of what the assembler saw.
struct AssemblerCounts {
  std::uint64_t rows = 0;
  std::uint64_t wire_states = 0, raw_wrenches = 0, arm_states = 0, marker_frames = 0, shapes = 0;
  std::uint64_t markers_unordered = 0;    ///< frames the pipeline could not order (kept as received)
  std::uint64_t markers_truncated = 0;    ///< frames with more markers than the layout's columns
  std::uint64_t shape_size_mismatch = 0;  ///< shapes whose point count differs from the layout's
};

class RowAssembler {
 public:
  /// Throws std::invalid_argument (one line) on an invalid layout.
  explicit RowAssembler(Layout layout, Trigger trigger = Trigger::kMarkers,
                        estimation::MarkerOrderOptions order = {});

  /// The row for this wire state when the trigger is kWireState.
  std::optional<std::vector<double>> on_wire_state(const WireStateSample& s);
  void on_raw_wrench(const RawWrenchSample& s);
  void on_arm(const ArmSample& s);
  void on_shape(const ShapeSample& s);
  /// The row for this frame when the trigger is kMarkers.
  std::optional<std::vector<double>> on_markers(const MarkerSample& s);

  /// Markers (base wire frame) → m columns, order code, and p columns of `row` (also used by the
  /// simulator walk). Returns the order code (0, 1, 2).
  int fill_markers(const MarkerSample& s, std::vector<double>& row);

  [[nodiscard]] const Layout& layout() const { return layout_; }
  [[nodiscard]] const AssemblerCounts& counts() const { return counts_; }

 private:
  std::vector<double> make_row(std::int64_t stamp_ns);

  Layout layout_;
  Trigger trigger_;
  estimation::MarkerOrderOptions order_;
  AssemblerCounts counts_;
  std::optional<WireStateSample> state_;
  std::optional<RawWrenchSample> raw_;
  std::optional<ArmSample> arm_;
  std::optional<ShapeSample> shape_;
  std::optional<MarkerSample> markers_;
};

/// ns since the epoch → s (the t_s columns).
double to_seconds(std::int64_t stamp_ns);

}  // namespace ftwire::dataset
