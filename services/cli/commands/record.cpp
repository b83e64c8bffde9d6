/// `ftwire record`: writes what is on the bus into a recording in the shared/data layout (issue
/// #14, item 3), readable as is by `ftwire estimate --from` and `ftwire calibrate --from`.
///
///   ftwire record [--out DIR] [--mcap FILE] [--duration S] [--domain N]
///                 [--trigger markers|wire-state] [--markers V] [--poly-points M] [--shape-points N]
///
/// With --mcap (beside or instead of --out), every received message of the same topics also goes
/// into FILE, an MCAP file in the ROS 2 profile (cdr messages, ros2msg schemas from idl/, zstd
/// chunks; mcap_topics.hpp), which Foxglove and `ros2 bag` open and `ftwire replay` republishes.
/// Its chunks reach the kernel at least once a second; at the stop (duration, SIGINT, SIGTERM)
/// the last chunk and the summary are written, so the file is complete.
///
/// Subscribes to WireState (rt/wire/ft, base wire frame, calibrated when the sensing pipeline
/// is), the raw wrench (rt/wire/ft_raw, sensor frame), ArmState (both grippers), MarkerSet,
/// WireShape and the latched WireParams; one row of DIR/samples.csv per marker frame (or per
/// wire state) with the latest of every other stream (columns: dataset/row_layout.hpp). No row
/// it cannot fill: the first waits for a sample of every stream that has a writer on the bus (at
/// most 2 s), and none is made while the latest wire state is older than 0.5 s at the trigger
/// (ftwire-sensing dead: rows stop until it is back); those triggers are counted (summary
/// skipped_waiting / skipped_stale, meta.json "skipped"). Rows are
/// handed to the kernel as they come (dataset/csv_writer.hpp), so Ctrl-C, SIGTERM or a dead peer
/// lose nothing already received. DIR/meta.json (frames, units, source, wire parameters, ftwire
/// version) is written at the start and rewritten with the counts at the end.
///
/// Stops after --duration seconds (0: until SIGINT/SIGTERM). Last stdout line:
///   {"rows":n,"wire_states":n,"raw_wrenches":n,"arm_states":n,"marker_frames":n,"shapes":n,
///    "markers_unordered":n,"skipped_waiting":n,"skipped_stale":n,"seconds":x,"out":"DIR"
///    [,"mcap":"FILE","mcap_messages":n]}
/// Exit 0 when stopped as asked, 1 on a write error (rows before it are kept), 2 on bad input,
/// 1 with "middleware error" when DDS cannot start.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <unistd.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>

#include "command_registry.hpp"
#include "commands/mcap_topics.hpp"
#include "commands/wire_options.hpp"
#include "dds_options.hpp"
#include "ftwire/dataset/csv_writer.hpp"
#include "ftwire/dataset/meta.hpp"
#include "ftwire/dataset/row_assembler.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"

namespace ftwire::cli {
namespace {

namespace msg = wire_msgs::msg;
using nlohmann::ordered_json;
using wire_options::BadInput;

std::atomic<bool> g_stop{false};
void on_stop_signal(int /*sig*/) { g_stop.store(true); }

/// The bus side of the recorder: one subscription per recorded topic, each handing every
/// received message to its callback (on the middleware's threads). Kept apart from what is
/// done with the messages, so another sink (e.g. an MCAP writer) can use the same tap.
struct BusTapCallbacks {
  using Meta = dds::SampleMeta;
  std::function<void(const msg::WireState&, const Meta&)> wire_state;
  std::function<void(const geometry_msgs::msg::WrenchStamped&, const Meta&)> raw_wrench;
  std::function<void(const msg::ArmState&, const Meta&)> arm_state;
  std::function<void(const msg::MarkerSet&, const Meta&)> markers;
  std::function<void(const msg::WireShape&, const Meta&)> shape;
  std::function<void(const msg::WireParams&, const Meta&)> params;
};

class BusTap {
 public:
  BusTap(const std::shared_ptr<dds::Participant>& p, BusTapCallbacks cb) : cb_(std::move(cb)) {
    using dds::Role;
    namespace t = dds::topics;
    state_ = std::make_unique<dds::Subscriber<msg::WireStatePubSubType>>(
        p, t::kWireState, Role::kSensorStream,
        [this](const auto& m, const auto& meta) { cb_.wire_state(m, meta); });
    raw_ = std::make_unique<dds::Subscriber<geometry_msgs::msg::WrenchStampedPubSubType>>(
        p, t::kRawWrench, Role::kSensorStream,
        [this](const auto& m, const auto& meta) { cb_.raw_wrench(m, meta); });
    arm_ = std::make_unique<dds::Subscriber<msg::ArmStatePubSubType>>(
        p, t::kArmState, Role::kSensorStream,
        [this](const auto& m, const auto& meta) { cb_.arm_state(m, meta); });
    markers_ = std::make_unique<dds::Subscriber<msg::MarkerSetPubSubType>>(
        p, t::kMarkers, Role::kSensorStream,
        [this](const auto& m, const auto& meta) { cb_.markers(m, meta); });
    shape_ = std::make_unique<dds::Subscriber<msg::WireShapePubSubType>>(
        p, t::kShape, Role::kSensorStream, [this](const auto& m, const auto& meta) { cb_.shape(m, meta); });
    params_ = std::make_unique<dds::Subscriber<msg::WireParamsPubSubType>>(
        p, t::kParams, Role::kLatched, [this](const auto& m, const auto& meta) { cb_.params(m, meta); });
  }
  /// dataset::Stream bits of the row streams with at least one matched writer on the bus.
  [[nodiscard]] unsigned matched_streams() const {
    unsigned m = 0;
    if (state_ && state_->matched() > 0) m |= dataset::kStreamWireState;
    if (raw_ && raw_->matched() > 0) m |= dataset::kStreamRawWrench;
    if (arm_ && arm_->matched() > 0) m |= dataset::kStreamArm;
    if (markers_ && markers_->matched() > 0) m |= dataset::kStreamMarkers;
    if (shape_ && shape_->matched() > 0) m |= dataset::kStreamShape;
    return m;
  }
  /// Stops every callback (readers deleted) before the sink goes away.
  void close() {
    state_.reset();
    raw_.reset();
    arm_.reset();
    markers_.reset();
    shape_.reset();
    params_.reset();
  }
  ~BusTap() { close(); }
  BusTap(const BusTap&) = delete;
  BusTap& operator=(const BusTap&) = delete;

 private:
  BusTapCallbacks cb_;
  std::unique_ptr<dds::Subscriber<msg::WireStatePubSubType>> state_;
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::WrenchStampedPubSubType>> raw_;
  std::unique_ptr<dds::Subscriber<msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Subscriber<msg::MarkerSetPubSubType>> markers_;
  std::unique_ptr<dds::Subscriber<msg::WireShapePubSubType>> shape_;
  std::unique_ptr<dds::Subscriber<msg::WireParamsPubSubType>> params_;
};

// DDS message → the dataset library's plain samples.
dataset::WireStateSample to_sample(const msg::WireState& m) {
  return {dds::from_msg_time(m.header().stamp()), dds::from_array(m.a()), m.flags(), m.seq()};
}
dataset::RawWrenchSample to_sample(const geometry_msgs::msg::WrenchStamped& m) {
  return {dds::from_msg_time(m.header().stamp()), dds::from_wrench(m.wrench())};
}
dataset::ArmSample to_sample(const msg::ArmState& m) {
  return {dds::from_msg_time(m.header().stamp()), dds::from_msg(m.base_world()),
          dds::from_msg(m.second_world()), dds::from_msg(m.b()), m.moving()};
}
dataset::MarkerSample to_sample(const msg::MarkerSet& m) {
  dataset::MarkerSample s;
  s.stamp_ns = dds::from_msg_time(m.header().stamp());
  s.ordered = m.ordered();
  for (const auto& p : m.markers()) s.points.push_back(dds::from_point(p));
  return s;
}
dataset::ShapeSample to_sample(const msg::WireShape& m) {
  dataset::ShapeSample s;
  s.stamp_ns = dds::from_msg_time(m.header().stamp());
  for (const auto& p : m.points()) s.points.push_back(dds::from_point(p));
  s.point_std = m.point_std();
  s.stable = m.stable();
  s.source_sequence = m.source_sequence();
  return s;
}

ordered_json params_json(const msg::WireParams& p) {
  return {{"c_Nm2", {p.c()[0], p.c()[1], p.c()[2]}},
          {"length_m", p.length()},
          {"sigma_c_Nm2", {p.sigma_c()[0], p.sigma_c()[1], p.sigma_c()[2]}},
          {"sigma_length_m", p.sigma_length()},
          {"converged", p.converged()},
          {"method", p.method()},
          {"from", std::string(dds::topics::kParams)}};
}

struct Options {
  DdsOptions dds;
  std::string out;
  std::string mcap;
  double duration_s = 0.0;
  std::string trigger = "markers";
  int markers = 11;
  int poly_points = 100;
  int shape_points = 100;
};

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.out.empty() && o.mcap.empty()) throw BadInput("--out DIR or --mcap FILE is required");
  const bool csv = !o.out.empty();
  if (!(o.duration_s >= 0.0)) throw BadInput("--duration: must be >= 0 s (0: until Ctrl-C)");
  dataset::Trigger trigger = dataset::Trigger::kMarkers;
  if (o.trigger == "wire-state")
    trigger = dataset::Trigger::kWireState;
  else if (o.trigger != "markers")
    throw BadInput("--trigger: '" + o.trigger + "' (expected markers or wire-state)");
  dataset::Layout layout;
  layout.markers = o.markers;
  layout.poly_points = o.poly_points;
  layout.shape_points = o.shape_points;
  if (auto e = layout.validate()) throw BadInput(*e);
  if (!o.mcap.empty() && std::filesystem::exists(o.mcap))
    throw BadInput("--mcap: " + o.mcap + " exists (refused: a recording is never overwritten)");
  if (csv) {
    if (auto e = dataset::prepare_output_dir(o.out)) throw BadInput(*e);
  }

  dataset::RowAssembler assembler(layout, trigger);
  dataset::CsvWriter writer;
  if (csv) {
    if (auto e = writer.open(o.out + "/samples.csv", layout.header())) throw BadInput(*e);
  }
  mcap_topics::McapSink mcap;
  if (!o.mcap.empty()) {
    if (auto e = mcap.open(o.mcap)) throw BadInput("--mcap: " + *e);
  }

  std::mutex mutex;  // over assembler, writer, the latest params and the error
  std::optional<msg::WireParams> params;
  std::optional<std::uint32_t> last_flags;
  std::string write_error;
  std::atomic<std::int64_t> last_rx_ns{0};
  ordered_json source = {{"kind", "dds"},
                         {"domain", o.dds.domain},
                         {"trigger", o.trigger},
                         {"topics",
                          {std::string(dds::topics::kWireState), std::string(dds::topics::kRawWrench),
                           std::string(dds::topics::kArmState), std::string(dds::topics::kMarkers),
                           std::string(dds::topics::kShape), std::string(dds::topics::kParams)}}};
  auto meta_fields = [&](bool final_write) {
    ordered_json f;
    f["source"] = source;
    f["wire"] = params ? params_json(*params) : ordered_json(nullptr);
    f["wrench_calibrated"] =
        last_flags ? ordered_json((*last_flags & msg::WireState_Constants::FLAG_UNCALIBRATED) == 0)
                   : ordered_json(nullptr);
    f["complete"] = final_write;
    if (final_write) {
      const auto& c = assembler.counts();
      f["rows"] = writer.rows();
      f["received"] = {{"wire_states", c.wire_states},
                       {"raw_wrenches", c.raw_wrenches},
                       {"arm_states", c.arm_states},
                       {"marker_frames", c.marker_frames},
                       {"shapes", c.shapes}};
      f["markers_unordered"] = c.markers_unordered;
      f["markers_truncated"] = c.markers_truncated;
      f["shape_size_mismatch"] = c.shape_size_mismatch;
      f["skipped"] = {{"waiting_for_streams", c.skipped_waiting},
                      {"stale_wire_state", c.skipped_stale_state}};
    }
    return dataset::make_meta(layout, f);
  };
  if (csv) {
    if (auto e = dataset::write_meta(o.out, meta_fields(false))) throw BadInput(*e);
  }

  auto write_row = [&](const std::optional<std::vector<double>>& row) {
    if (!csv || !row || !write_error.empty()) return;
    if (auto e = writer.write(*row)) write_error = *e;
  };
  // No row the recorder cannot fill (dataset::RowGate): a row waits for the first sample of
  // every stream that has a writer on the bus (at most kMaxWait after the first trigger), and
  // none is made while the latest wire state is older than kMaxStateAge at the trigger
  // (ftwire-sensing dead or stalled: the wrench would not belong to the markers). Which streams
  // have writers is read by the main loop (never under `mutex`: asking a reader for its match
  // status inside another reader's callback could deadlock with the middleware's own locks) and
  // known once all five matched or kSettle after the tap was made (discovery: 1 s was too short
  // at a load average of 7, the ArmState writer matched later and row 0 had NaN arm columns);
  // until then triggers wait.
  // Measured on this 2-core machine: the five streams' first samples came 0.01–3.0 s after the
  // tap (skipped_waiting 1–301 frames over 30 runs), and a shape writer that matched just after a 3 s settle
  // left row 0 without shape columns. kMaxWait outlasts kSettle, so rows wait until the streams on the bus
  // are known (a 2 s wait against a 3 s settle wrote 65 rows without shape columns).
  constexpr auto kSettle = std::chrono::milliseconds(5000);
  constexpr std::int64_t kMaxWait = 6'000'000'000LL;
  constexpr std::int64_t kMaxStateAge = 500'000'000LL;
  constexpr unsigned kAllStreams = dataset::kStreamWireState | dataset::kStreamRawWrench |
                                   dataset::kStreamArm | dataset::kStreamMarkers | dataset::kStreamShape;
  constexpr unsigned kUnknown = ~0u;
  std::atomic<unsigned> streams_on_bus{kUnknown};
  auto update_gate = [&] {
    dataset::RowGate g;
    g.max_wait_ns = kMaxWait;
    g.max_state_age_ns = kMaxStateAge;
    g.required = streams_on_bus.load() | dataset::kStreamWireState;
    assembler.set_gate(g);
  };
  // The MCAP copy of every message (under the lock), CDR as Fast DDS serialises it.
  namespace t = dds::topics;
  auto record_mcap = [&]<class PST>(std::string_view topic, const typename PST::type& m,
                                    const dds::SampleMeta& meta) {
    if (!mcap.is_open() || !write_error.empty()) return;
    if (auto e = mcap.write<PST>(topic, m, meta.receive_stamp_ns, meta.source_stamp_ns)) write_error = *e;
  };
  auto touch = [&] { last_rx_ns.store(dds::now_ns(), std::memory_order_relaxed); };
  BusTapCallbacks cb;
  cb.wire_state = [&](const msg::WireState& m, const dds::SampleMeta& meta) {
    touch();
    std::lock_guard lock(mutex);
    last_flags = m.flags();
    record_mcap.operator()<msg::WireStatePubSubType>(t::kWireState, m, meta);
    if (trigger == dataset::Trigger::kWireState) update_gate();
    write_row(assembler.on_wire_state(to_sample(m)));
  };
  cb.raw_wrench = [&](const geometry_msgs::msg::WrenchStamped& m, const dds::SampleMeta& meta) {
    touch();
    std::lock_guard lock(mutex);
    record_mcap.operator()<geometry_msgs::msg::WrenchStampedPubSubType>(t::kRawWrench, m, meta);
    assembler.on_raw_wrench(to_sample(m));
  };
  cb.arm_state = [&](const msg::ArmState& m, const dds::SampleMeta& meta) {
    touch();
    std::lock_guard lock(mutex);
    record_mcap.operator()<msg::ArmStatePubSubType>(t::kArmState, m, meta);
    assembler.on_arm(to_sample(m));
  };
  cb.markers = [&](const msg::MarkerSet& m, const dds::SampleMeta& meta) {
    touch();
    std::lock_guard lock(mutex);
    record_mcap.operator()<msg::MarkerSetPubSubType>(t::kMarkers, m, meta);
    if (trigger == dataset::Trigger::kMarkers) update_gate();
    write_row(assembler.on_markers(to_sample(m)));
  };
  cb.shape = [&](const msg::WireShape& m, const dds::SampleMeta& meta) {
    touch();
    std::lock_guard lock(mutex);
    record_mcap.operator()<msg::WireShapePubSubType>(t::kShape, m, meta);
    assembler.on_shape(to_sample(m));
  };
  cb.params = [&](const msg::WireParams& m, const dds::SampleMeta& meta) {
    std::lock_guard lock(mutex);
    record_mcap.operator()<msg::WireParamsPubSubType>(t::kParams, m, meta);
    params = m;
  };

  g_stop.store(false);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  auto participant = o.dds.make_participant("ftwire-record");
  BusTap tap(participant, cb);
  const auto tap_made = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const std::string into = csv && !o.mcap.empty() ? o.out + " and " + o.mcap : (csv ? o.out : o.mcap);
  std::fprintf(stderr, "ftwire record: recording DDS domain %d into %s (%s)\n", o.dds.domain, into.c_str(),
               o.duration_s > 0 ? (std::to_string(o.duration_s) + " s").c_str() : "until Ctrl-C");
  bool warned_silent = false;
  bool params_in_meta = false;
  std::string stopped_by = "signal";
  auto last_mcap_flush = std::chrono::steady_clock::now();
  while (!g_stop.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (o.duration_s > 0 && elapsed >= o.duration_s) {
      stopped_by = "duration";
      break;
    }
    const unsigned matched = tap.matched_streams();
    if (streams_on_bus.load() != kUnknown || matched == kAllStreams ||
        std::chrono::steady_clock::now() - tap_made >= kSettle)
      streams_on_bus.store(matched);
    std::lock_guard lock(mutex);
    if (!write_error.empty()) break;
    // The open MCAP chunk reaches the kernel at least once a second (a kill loses at most that).
    if (mcap.is_open() && std::chrono::steady_clock::now() - last_mcap_flush > std::chrono::seconds(1)) {
      last_mcap_flush = std::chrono::steady_clock::now();
      if (auto e = mcap.flush()) write_error = *e;
    }
    if (csv && params && !params_in_meta) {  // the wire's parameters as soon as they are known
      params_in_meta = true;
      if (auto e = dataset::write_meta(o.out, meta_fields(false))) write_error = *e;
    }
    // A dead peer loses nothing: say so once and keep recording what still comes.
    const std::int64_t rx = last_rx_ns.load(std::memory_order_relaxed);
    if (rx != 0 && dds::now_ns() - rx > 2'000'000'000LL) {
      if (!warned_silent)
        std::fprintf(stderr, "ftwire record: nothing received for 2 s (publishers gone?)\n");
      warned_silent = true;
    } else if (rx != 0) {
      warned_silent = false;
    }
    if (tty) std::fprintf(stderr, "\r%zu rows, %.0f s", writer.rows(), elapsed);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  tap.close();  // no callback runs after this
  if (tty) std::fprintf(stderr, "\n");
  writer.close();
  std::optional<std::string> mcap_error;
  if (mcap.is_open()) mcap_error = mcap.close();  // last chunk, summary, footer: a complete file
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  source["stopped_by"] = write_error.empty() ? stopped_by : "write error";
  source["seconds"] = seconds;
  const auto meta_error = csv ? dataset::write_meta(o.out, meta_fields(true)) : std::nullopt;
  const auto& c = assembler.counts();
  ordered_json summary = {{"rows", writer.rows()},
                          {"wire_states", c.wire_states},
                          {"raw_wrenches", c.raw_wrenches},
                          {"arm_states", c.arm_states},
                          {"marker_frames", c.marker_frames},
                          {"shapes", c.shapes},
                          {"markers_unordered", c.markers_unordered},
                          {"skipped_waiting", c.skipped_waiting},
                          {"skipped_stale", c.skipped_stale_state},
                          {"seconds", seconds},
                          {"out", o.out}};
  if (!o.mcap.empty()) {
    summary["mcap"] = o.mcap;
    summary["mcap_messages"] = mcap.messages();
  }
  std::cout << summary.dump() << std::endl;
  if (mcap_error) {
    std::cerr << "ftwire record: " << *mcap_error << "\n";
    return 1;
  }
  if (!write_error.empty()) {
    std::cerr << "ftwire record: " << write_error << " (" << writer.rows() << " rows kept)\n";
    return 1;
  }
  if (meta_error) {
    std::cerr << "ftwire record: " << *meta_error << "\n";
    return 1;
  }
  std::fprintf(stderr, "ftwire record: %zu rows, %llu MCAP messages (%s)\n", writer.rows(),
               static_cast<unsigned long long>(mcap.messages()), stopped_by.c_str());
  return 0;
}

std::function<int()> setup_record(CLI::App& app) {
  app.description(
      "Record the bus (wire state raw and processed, arm state, markers, shape) into DIR/samples.csv "
      "(shared/data layout, readable by estimate and calibrate --from) and DIR/meta.json, and/or every "
      "message into an MCAP file (--mcap, ROS 2 profile: Foxglove, ros2 bag, ftwire replay)");
  auto o = std::make_shared<Options>();
  o->dds.add_to(app);
  app.add_option("--out", o->out, "output directory (created; refused if it holds samples.csv)");
  app.add_option(
      "--mcap", o->mcap,
      "also (or only) write every message into this MCAP file (ROS 2 profile; refused if it exists)");
  app.add_option("--duration", o->duration_s, "seconds to record (default 0: until Ctrl-C / SIGTERM)");
  app.add_option("--trigger", o->trigger, "one row per marker frame (markers, default) or per wire state");
  app.add_option("--markers", o->markers, "marker columns m0..m<V-1> (default 11)");
  app.add_option("--poly-points", o->poly_points,
                 "marker polynomial columns p0..p<M-1> (default 100, 0: none)");
  app.add_option("--shape-points", o->shape_points, "WireShape columns s0..s<N-1> (default 100, 0: none)");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire record: " << e.what() << "\n";
      return 2;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("record", setup_record);

}  // namespace ftwire::cli
