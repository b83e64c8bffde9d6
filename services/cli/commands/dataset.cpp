/// `ftwire dataset`: a simulated dataset in the recording layout (issue #14, item 4).
///
///   ftwire dataset --sim PRESET --samples N --seed S --out DIR [--stride K] [--drift]
///                  [--filter none|first_order|butterworth2 --cutoff-hz F]
///
/// The simulator runs in-process in lockstep (sim::World of PRESET with world seed S: wire with
/// its weight, the F/T sensor with noise, bias, cross-talk, quadratic term and spikes, mocap with
/// noise, occlusions and shuffling, the noisy speed-limited arm) and the second gripper walks
/// through random stable configurations within reach (sim/dataset_walk.hpp, walk seed S); every
/// K-th mocap frame (100 Hz) is one row. DIR/samples.csv has the columns of `ftwire record`
/// (dataset/row_layout.hpp: wrench of the robot-side sensing pipeline without calibration, base
/// wire frame; raw sensor sample; ordered markers; marker polynomial; arm state) plus the truth
/// true_tau_x … true_f_z, true_b_*, true_stable; DIR/meta.json says what they are. The bias
/// drift is off unless --drift (a tare's job; a static calibration cannot learn it). --filter
/// puts the sensing pipeline's low-pass filter (sensing/low_pass_filter.hpp, at the sensor's
/// rate) before the rows, as a deployed ftwire-sensing with that `filter:` would: less noise in
/// the row's wrench for a lag behind the moving arm (none by default: one raw sample per row).
///
/// A progress bar on stderr when it is a terminal. Last stdout line:
///   {"rows":n,"seconds":x,"samples_per_s":x,"simulated_s":x,"snaps":n,"solver_failures":n,
///    "unordered":n,"out":"DIR"}
/// Exit 0 on success, 1 on a runtime failure (rows written before it are kept), 2 on bad input.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "command_registry.hpp"
#include "commands/wire_options.hpp"
#include "ftwire/dataset/csv_writer.hpp"
#include "ftwire/dataset/meta.hpp"
#include "ftwire/sensing/low_pass_filter.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sim/dataset_walk.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::ordered_json;
using wire_options::BadInput;
using wire_options::parse_int;

struct Options {
  std::string preset;
  std::string samples_text;
  std::string seed_text = "1";
  std::string stride_text = "1";
  std::string out;
  bool drift = false;
  std::string filter = "none";
  std::string cutoff_text;
};

ordered_json vec_json(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.preset.empty()) throw BadInput("--sim PRESET is required");
  if (o.samples_text.empty()) throw BadInput("--samples N is required");
  if (o.out.empty()) throw BadInput("--out DIR is required");
  const long samples = parse_int(o.samples_text, "--samples", 1, 10000000);
  const long seed = parse_int(o.seed_text, "--seed", 0, 2147483647);
  const long stride = parse_int(o.stride_text, "--stride", 1, 100000);
  sim::WorldConfig wc;
  try {
    wc = sim::WorldConfig::from_preset(o.preset);
  } catch (const std::invalid_argument& e) {
    throw BadInput(e.what());
  }
  wc.seed = static_cast<std::uint64_t>(seed);
  if (!o.drift) wc.sensor.drift_std.setZero();
  sensing::PipelineConfig pc = sim::pipeline_config_for(wc.sensor, wc.gravity);
  const auto filter_type = sensing::filter_type_from_string(o.filter);
  if (!filter_type)
    throw BadInput("--filter must be none, first_order or butterworth2 (got '" + o.filter + "')");
  pc.filter.type = *filter_type;
  if (*filter_type == sensing::FilterType::kNone) {
    if (!o.cutoff_text.empty()) throw BadInput("--cutoff-hz needs --filter first_order or butterworth2");
  } else {
    if (o.cutoff_text.empty()) throw BadInput("--filter " + o.filter + " needs --cutoff-hz F");
    pc.filter.cutoff_hz = wire_options::parse_number(o.cutoff_text, "--cutoff-hz");
    if (auto e = pc.filter.validate()) throw BadInput("--cutoff-hz: " + *e);
  }
  if (auto e = dataset::prepare_output_dir(o.out)) throw BadInput(*e);
  std::unique_ptr<sim::World> world;
  try {
    world = std::make_unique<sim::World>(wc);
  } catch (const std::invalid_argument& e) {
    throw BadInput(std::string("simulator: ") + e.what());
  }
  sensing::Pipeline pipeline(pc);
  dataset::Layout layout;
  layout.markers = wc.mocap.markers;
  layout.shape_points = 0;  // no shape estimator in the loop
  layout.extra = sim::sim_truth_columns();
  sim::SimDatasetOptions so;
  so.samples = static_cast<int>(samples);
  so.stride = static_cast<int>(stride);
  so.seed = static_cast<std::uint64_t>(seed);

  const rod::WireParams model = wc.wire.params();
  const geometry::Vec3 g_base = world->gravity_base();
  ordered_json fields;
  fields["source"] = {
      {"kind", "sim"},
      {"preset", o.preset},
      {"seed", seed},
      {"samples", samples},
      {"stride", stride},
      {"drift", o.drift},
      {"walk", "random stable configurations of the gravity-free nominal model (sim/dataset_walk.hpp)"}};
  fields["wire"] = {
      {"preset", o.preset},          {"c_Nm2", vec_json(wc.wire.c)},           {"length_m", wc.wire.L},
      {"rho_a_kg_m", wc.wire.rho_a}, {"u_rest_1_m", vec_json(wc.wire.u_rest)}, {"radius_m", wc.wire.radius}};
  fields["gravity_world_m_s2"] = vec_json(wc.gravity);
  fields["gravity_base_m_s2"] = vec_json(g_base);
  fields["sensor"] = {
      {"rate_hz", wc.sensor.rate_hz},
      {"noise_std", vec_json(wc.sensor.noise_std)},
      {"bias", vec_json(wc.sensor.bias)},
      {"quadratic", vec_json(wc.sensor.quadratic)},
      {"drift_std", vec_json(wc.sensor.drift_std)},
      {"spike_probability", wc.sensor.spike_probability},
      {"pipeline", std::string("frame, gripper weight and tare bias removed; ") +
                       (pc.filter.type == sensing::FilterType::kNone
                            ? "no filter"
                            : o.filter + " low-pass at " + o.cutoff_text + " Hz") +
                       ", no calibration"},
      {"filter",
       {{"type", o.filter},
        {"cutoff_hz", pc.filter.type == sensing::FilterType::kNone ? ordered_json(nullptr)
                                                                   : ordered_json(pc.filter.cutoff_hz)}}}};
  fields["mocap"] = {{"markers", wc.mocap.markers},
                     {"noise_std_m", wc.mocap.noise_std},
                     {"occlusion_probability", wc.mocap.occlusion_probability},
                     {"rate_hz", wc.mocap.rate_hz}};
  fields["wrench_calibrated"] = false;
  fields["complete"] = false;
  if (auto e = dataset::write_meta(o.out, dataset::make_meta(layout, fields))) throw BadInput(*e);

  dataset::CsvWriter writer;
  if (auto e = writer.open(o.out + "/samples.csv", layout.header())) throw BadInput(*e);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  int shown = -1;
  auto progress = [&](int rows) {
    if (!tty) return;
    const int pct = static_cast<int>(100.0 * rows / static_cast<double>(samples));
    if (pct == shown && rows != samples) return;
    shown = pct;
    const int bar = pct * 40 / 100;
    std::fprintf(stderr, "\r[%s%s] %3d%% %d/%ld", std::string(static_cast<std::size_t>(bar), '#').c_str(),
                 std::string(static_cast<std::size_t>(40 - bar), '.').c_str(), pct, rows, samples);
    if (rows == samples) std::fprintf(stderr, "\n");
  };
  const sim::SimDatasetResult r = sim::walk_sim_dataset(
      *world, pipeline, model, layout, so, [&](const std::vector<double>& row) { return writer.write(row); },
      progress);
  writer.close();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fields["complete"] = r.ok;
  fields["rows"] = r.rows;
  fields["walk"] = {{"waypoints", r.waypoints},      {"refused", r.refused},
                    {"abandoned", r.abandoned},      {"snaps", r.snaps},
                    {"solver_failures", r.failures}, {"unordered_frames", r.unordered},
                    {"simulated_s", r.simulated_s}};
  const auto meta_error = dataset::write_meta(o.out, dataset::make_meta(layout, fields));
  const ordered_json summary = {{"rows", r.rows},
                                {"seconds", seconds},
                                {"samples_per_s", seconds > 0 ? r.rows / seconds : 0.0},
                                {"simulated_s", r.simulated_s},
                                {"snaps", r.snaps},
                                {"solver_failures", r.failures},
                                {"unordered", r.unordered},
                                {"out", o.out}};
  std::cout << summary.dump() << std::endl;
  if (!r.ok) {
    std::cerr << "ftwire dataset: " << r.error << " (" << r.rows << " rows kept)\n";
    return 1;
  }
  if (meta_error) {
    std::cerr << "ftwire dataset: " << *meta_error << "\n";
    return 1;
  }
  return 0;
}

std::function<int()> setup_dataset(CLI::App& app) {
  app.description(
      "Simulated dataset: the in-process simulator walks random stable configurations; DIR/samples.csv in "
      "the "
      "recording layout (+ truth) and DIR/meta.json");
  auto o = std::make_shared<Options>();
  app.add_option("--sim", o->preset, "wire preset of the simulated world (e.g. nitinol-2mm-820)");
  app.add_option("--samples", o->samples_text, "rows to write");
  app.add_option("--seed", o->seed_text, "seed of the world and of the walk (default 1)");
  app.add_option("--out", o->out, "output directory (created; refused if it holds samples.csv)");
  app.add_option("--stride", o->stride_text,
                 "one row every K mocap frames (default 1: 100 rows per simulated s)");
  app.add_flag("--drift", o->drift, "keep the sensor's bias drift (off by default)");
  app.add_option("--filter", o->filter,
                 "sensing low-pass before the rows: none (default), first_order or butterworth2");
  app.add_option("--cutoff-hz", o->cutoff_text,
                 "the filter's -3 dB frequency, Hz (0 < F < 0.49 x sensor rate)");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire dataset: " << e.what() << "\n";
      return 2;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("dataset", setup_dataset);

}  // namespace ftwire::cli
