#pragma once
/// @file Row assembly: the latest sample of every stream is kept, and each trigger (a marker
/// frame by default: the shared/data layout has one row per marker set; or each wire state)
/// makes one row of the layout (row_layout.hpp) from them. Unordered markers are ordered by the
/// marker pipeline (estimation/marker_pipeline.hpp); a frame that cannot be ordered keeps its
/// markers as received (markers_order = 0), so nothing is lost. Not thread-safe: the caller
/// serialises (the recorder holds one mutex over all callbacks).
///
/// A RowGate (off by default) keeps rows that cannot be filled out of the file: no row until
/// every required stream has delivered a sample (the recorder requires those with a writer on
/// the bus), at most `max_wait_ns` of trigger time after the first trigger (then the missing
/// streams' columns are NaN); and, with `max_state_age_ns`, no row whose latest wire state is
/// older than that at the trigger's stamp (a dead ftwire-sensing: the wrench would be stale).
/// Rows not made are counted (AssemblerCounts::skipped_*), never numbered.
#include <cstdint>
#include <optional>
#include <vector>

#include "ftwire/dataset/bus_samples.hpp"
#include "ftwire/dataset/row_layout.hpp"
#include "ftwire/estimation/marker_pipeline.hpp"

namespace ftwire::dataset {

enum class Trigger { kMarkers, kWireState };

/// Streams of a row, as bits (RowGate::required).
enum Stream : unsigned {
  kStreamWireState = 1u << 0,
  kStreamRawWrench = 1u << 1,
  kStreamArm = 1u << 2,
  kStreamMarkers = 1u << 3,
  kStreamShape = 1u << 4,
};

/// Which rows are made (see the file comment). Default: every trigger makes a row.
struct RowGate {
  unsigned required = 0;              ///< Stream bits whose first sample a row waits for
  std::int64_t max_wait_ns = 0;       ///< > 0: wait no longer than this after the first trigger
  std::int64_t max_state_age_ns = 0;  ///< > 0: no row when the wire state is older than this
};

/// Counters of what the assembler saw.
struct AssemblerCounts {
  std::uint64_t rows = 0;
  std::uint64_t wire_states = 0, raw_wrenches = 0, arm_states = 0, marker_frames = 0, shapes = 0;
  std::uint64_t markers_unordered = 0;    ///< frames the pipeline could not order (kept as received)
  std::uint64_t markers_truncated = 0;    ///< frames with more markers than the layout's columns
  std::uint64_t shape_size_mismatch = 0;  ///< shapes whose point count differs from the layout's
  std::uint64_t skipped_waiting = 0;      ///< triggers before every required stream had a sample
  std::uint64_t skipped_stale_state = 0;  ///< triggers whose wire state was older than max_state_age_ns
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

  /// Replaces the gate (the recorder updates `required` as writers appear on the bus).
  void set_gate(const RowGate& gate) { gate_ = gate; }
  [[nodiscard]] const RowGate& gate() const { return gate_; }
  /// Stream bits of which a sample was received.
  [[nodiscard]] unsigned received() const;

  [[nodiscard]] const Layout& layout() const { return layout_; }
  [[nodiscard]] const AssemblerCounts& counts() const { return counts_; }

 private:
  std::vector<double> make_row(std::int64_t stamp_ns);
  /// The gate's verdict for a trigger at `stamp_ns` (counts a refusal).
  bool admit(std::int64_t stamp_ns);

  Layout layout_;
  Trigger trigger_;
  estimation::MarkerOrderOptions order_;
  AssemblerCounts counts_;
  RowGate gate_;
  std::optional<std::int64_t> first_trigger_ns_;
  std::optional<WireStateSample> state_;
  std::optional<RawWrenchSample> raw_;
  std::optional<ArmSample> arm_;
  std::optional<ShapeSample> shape_;
  std::optional<MarkerSample> markers_;
};

/// ns since the epoch → s (the t_s columns).
double to_seconds(std::int64_t stamp_ns);

}  // namespace ftwire::dataset
