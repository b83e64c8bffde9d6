/// `ftwire calibrate`: linear calibration of the F/T sensor against the Kirchhoff model (thesis
/// §4.2.1): raw wrenches with matching marker sets over many configurations → per sample the
/// shape fit of common/rod (the model's wrench a for the measured shape) → least-squares fit of
/// a ≈ G·w + o (6×6 gain + offset) → calibration file (common/sensing calibration.hpp) that
/// ftwire-sensing loads with `pipeline: {calibration: {type: file, file: FILE}}`.
///
///   ftwire calibrate --sim PRESET [--samples N] [--seed S] [--average N] [--no-gravity]
///                    [--drift] [--record CSV] --out FILE [model and fit options]
///   ftwire calibrate --from CSV --out FILE [--ordered] [--gravity gx,gy,gz [--rho-a X]]
///                    [model and fit options]
///   model: [--model PRESET] [--c c1,c2,c3] [--length L] [--rho-a X]   (default: the --sim
///          preset; required for --from unless given)
///   fit:   [--max-fit-rms MM] [--min-markers N] [--gravity-free-fit]
///
/// Model wrench of a sample: with gravity (--sim without --no-gravity, or --from with --gravity)
/// the gravity-aware fit of sensing/loaded_model_wrench.hpp — the loaded rod (line density ρA:
/// --rho-a X kg/m, default the model preset's; gravity in the BASE WIRE frame: the world's for
/// --sim, --gravity gx,gy,gz m/s² for --from) fitted to the markers, seeded by the gravity-free
/// fit of common/rod; otherwise (or with --gravity-free-fit) the gravity-free fit alone, which
/// under gravity learns the wire's weight into the calibration.
///
/// --sim: the simulator runs in-process (sim::World with its raw sensor model: gripper weight,
/// bias, cross-talk, quadratic non-linearity, noise; spikes off; bias drift only with --drift,
/// since a static calibration cannot learn a random walk — re-taring handles it) and the arm walks
/// through random stable configurations (sim/recording.hpp); the sensor samples go
/// through the sensing pipeline of a service configured for that sensor (frame of the mounting,
/// gripper weight compensation, tare bias, no filter, no calibration): the calibration maps THAT
/// pipeline's wire-frame output to the model wrench, so load it into a pipeline with the same
/// frame/gravity/tare settings. At rest, `average` samples are averaged per configuration.
/// --record writes the collected samples in the --from layout (replay with --from), plus the
/// simulator's true wrench in columns true_tau_x … true_f_z.
///
/// --from CSV layout (one header row, any column order, other columns ignored, `nan` = missing
/// marker): `sample` (optional index), `tau_x,tau_y,tau_z,f_x,f_y,f_z` = the sensed wrench in
/// the base gripper's WIRE frame (N·m, N, torque first: the pipeline's output without its
/// calibration stage), `m0_x,m0_y,m0_z,…,m<k>_z` = marker positions in the base wire frame (m).
/// This is the layout of shared/data/nitinol-2mm-820/samples.csv (there the markers are ordered
/// from the base: pass --ordered).
///
/// Output: one JSON line on stdout
///   {"ok":true,"source":…,"out":FILE,"records":n,"used":n,"rejected":n,"residual_rms":[6],
///    "uncalibrated_rms":[6],"condition":x,"gain":[[6]×6],"offset":[6],"fit_rms_mm_median":x,
///    "seconds":x}
/// (residuals per axis τx, τy, τz in N·m, fx, fy, fz in N: RMS of a − (G w + o) and of a − w),
/// and a human table on stderr. Exit 0 on success, 1 when the fit fails (too few usable
/// samples, rank deficient data: JSON {"ok":false,"error":…}), 2 on bad input (one line).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "commands/wire_options.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/calibration_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sensing/loaded_model_wrench.hpp"
#include "ftwire/sensing/rod_model_wrench.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/recording.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::json;

using wire_options::BadInput;
using wire_options::parse_number;

struct Options {
  std::string sim_preset;
  std::string from;
  std::string out;
  std::string record;
  std::string model_preset;
  std::string c_text;
  std::string length_text;
  std::string samples_text = "150";
  std::string seed_text = "1";
  std::string average_text = "20";
  std::string max_fit_rms_text = "5";
  std::string min_markers_text = "4";
  std::string gravity_text;
  std::string rho_a_text;
  std::string fit = "linear";  ///< calibration form: linear, quadratic, or auto (cross-validated)
  bool gravity_free_fit = false;
  bool no_gravity = false;
  bool drift = false;
  bool ordered = false;
};

long parse_int(const std::string& s, const char* option, long lo, long hi) {
  const double v = parse_number(s, option);
  if (std::floor(v) != v || v < static_cast<double>(lo) || v > static_cast<double>(hi))
    throw BadInput(std::string(option) + ": must be an integer in [" + std::to_string(lo) + ", " +
                   std::to_string(hi) + "] (got '" + s + "')");
  return static_cast<long>(v);
}

/// `rho_a` (kg/m): the model preset's line density, nothing without a preset.
rod::WireParams model_params(const Options& o, std::optional<double>* rho_a = nullptr) {
  const std::string preset = !o.model_preset.empty() ? o.model_preset : o.sim_preset;
  return wire_options::wire_params(preset, o.c_text, o.length_text, rho_a, "--model");
}

/// Writes records in the --from layout (markers padded with nan), plus the simulator's true
/// wrench `true_tau_x … true_f_z` (base wire frame; ignored by --from) when given.
void write_csv(const std::string& path, const std::vector<sensing::CalibrationRecord>& records,
               const std::vector<geometry::Vec6>& truth) {
  std::ofstream f(path);
  if (!f) throw BadInput("--record: cannot write '" + path + "'");
  std::size_t m = 0;
  for (const auto& r : records) m = std::max(m, r.markers.size());
  f << "sample,tau_x,tau_y,tau_z,f_x,f_y,f_z";
  for (std::size_t k = 0; k < m; ++k) f << ",m" << k << "_x,m" << k << "_y,m" << k << "_z";
  if (!truth.empty()) f << ",true_tau_x,true_tau_y,true_tau_z,true_f_x,true_f_y,true_f_z";
  f << '\n' << std::setprecision(10);
  for (std::size_t n = 0; n < records.size(); ++n) {
    const auto& r = records[n];
    f << r.index;
    for (int i = 0; i < 6; ++i) f << ',' << r.raw(i);
    for (std::size_t k = 0; k < m; ++k) {
      for (int d = 0; d < 3; ++d) {
        if (k < r.markers.size())
          f << ',' << r.markers[k](d);
        else
          f << ",nan";
      }
    }
    if (n < truth.size())
      for (int i = 0; i < 6; ++i) f << ',' << truth[n](i);
    f << '\n';
  }
  if (!f) throw BadInput("--record: write to '" + path + "' failed");
}

json vec_json(const geometry::Vec6& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v(i));
  return a;
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.sim_preset.empty() == o.from.empty()) throw BadInput("choose one source: --sim PRESET or --from CSV");
  if (o.out.empty()) throw BadInput("--out FILE is required");
  if (!o.record.empty() && o.sim_preset.empty()) throw BadInput("--record needs --sim");
  if (!o.gravity_text.empty() && o.from.empty())
    throw BadInput("--gravity is for --from (--sim uses the simulator's gravity)");
  std::optional<double> rho_a;
  const rod::WireParams params = model_params(o, &rho_a);
  if (!o.rho_a_text.empty()) {
    rho_a = parse_number(o.rho_a_text, "--rho-a");
    if (!(*rho_a >= 0.0)) throw BadInput("--rho-a: must be >= 0 (kg/m)");
  }
  // Gravity in the base wire frame for the loaded model fit (none = gravity-free fit).
  std::optional<geometry::Vec3> gravity_base;
  if (!o.gravity_text.empty()) {
    std::stringstream ss(o.gravity_text);
    std::string cell;
    std::vector<double> g;
    while (std::getline(ss, cell, ',')) g.push_back(parse_number(cell, "--gravity"));
    if (g.size() != 3)
      throw BadInput("--gravity: expected 3 comma-separated components gx,gy,gz (m/s², base wire frame)");
    gravity_base = geometry::Vec3(g[0], g[1], g[2]);
    if (!rho_a) throw BadInput("--gravity needs the wire's line density: --rho-a X (kg/m) or --model PRESET");
  }
  const double max_fit_rms_mm = parse_number(o.max_fit_rms_text, "--max-fit-rms");
  if (!(max_fit_rms_mm > 0.0)) throw BadInput("--max-fit-rms: must be > 0 (mm)");
  const auto min_markers = static_cast<std::size_t>(parse_int(o.min_markers_text, "--min-markers", 3, 1000));

  std::vector<sensing::CalibrationRecord> records;
  std::string source;
  json extra = json::object();
  if (!o.sim_preset.empty()) {
    const long samples = parse_int(o.samples_text, "--samples", 7, 100000);
    const long seed = parse_int(o.seed_text, "--seed", 0, 1L << 40);
    const long average = parse_int(o.average_text, "--average", 1, 10000);
    sim::WorldConfig wc;
    try {
      wc = sim::WorldConfig::from_preset(o.sim_preset);
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
    wc.seed = static_cast<std::uint64_t>(seed);
    if (o.no_gravity) wc.gravity.setZero();
    wc.sensor = wc.sensor.calibration();  // spikes off, everything else raw
    // Drift is a slow random walk of the bias: a tare removes it, a static calibration cannot
    // (over a run of minutes it would be learnt as a bogus gain). Off unless asked for.
    if (!o.drift) wc.sensor.drift_std.setZero();
    // A calibration run moves quickly between configurations (no experiment timing to respect).
    wc.arm.max_linear_speed = 0.2;
    wc.arm.max_angular_speed = 1.5;
    std::unique_ptr<sim::World> world;
    try {
      world = std::make_unique<sim::World>(wc);
    } catch (const std::invalid_argument& e) {
      throw BadInput(std::string("simulator: ") + e.what());
    }
    sensing::Pipeline pipeline(sim::pipeline_config_for(wc.sensor, wc.gravity));
    sim::SimRecordOptions ro;
    ro.samples = static_cast<int>(samples);
    ro.average = static_cast<int>(average);
    ro.seed = static_cast<std::uint64_t>(seed);
    const sim::SimRecordResult rec = sim::record_sim(*world, pipeline, params, ro);
    if (!rec.ok) throw std::runtime_error(rec.error);
    std::vector<geometry::Vec6> truth;
    for (const auto& r : rec.records) {
      records.push_back(r.record);
      truth.push_back(r.truth_a);
    }
    source = "sim:" + o.sim_preset + (o.no_gravity ? " (gravity off)" : "") + (o.drift ? " (drift on)" : "");
    extra["sim"] = {{"snaps", rec.snaps},
                    {"solver_failures", rec.failures},
                    {"commands_refused", rec.commands_refused},
                    {"timeouts", rec.timeouts},
                    {"unsettled", rec.unsettled},
                    {"simulated_s", 1e-9 * static_cast<double>(world->time_ns())}};
    if (!o.record.empty()) write_csv(o.record, records, truth);
    if (!o.no_gravity) gravity_base = world->gravity_base();
  } else {
    if (auto e = sensing::read_calibration_csv(o.from, records)) throw BadInput(*e);
    if (records.empty()) throw BadInput("calibration csv '" + o.from + "': no data rows");
    source = o.from;
  }

  rod::FitOptions fo;
  fo.ordered = o.ordered;
  sensing::PairBuildOptions po;
  po.max_fit_rms_m = max_fit_rms_mm * 1e-3;
  po.min_markers = min_markers;
  po.seed = sensing::PairBuildOptions::Seed::kRaw;
  std::vector<double> fit_rms;
  const bool loaded = gravity_base.has_value() && !o.gravity_free_fit && rho_a.value_or(0.0) > 0.0 &&
                      gravity_base->norm() > 0.0;
  if (gravity_base && !rho_a) throw BadInput("the loaded model fit needs --rho-a X (kg/m)");
  sensing::ModelWrenchFn base_fit;
  if (loaded) {
    sensing::LoadedFitOptions lo;
    lo.ordered = o.ordered;
    lo.seed_fit = fo;
    base_fit = sensing::make_loaded_model_wrench(params, *rho_a, *gravity_base, lo);
  } else {
    base_fit = sensing::make_rod_model_wrench(params, fo);
  }
  const sensing::ModelWrenchFn fit = [&](const std::vector<geometry::Vec3>& m,
                                         const std::optional<geometry::Vec6>& s) {
    sensing::ModelFit f = base_fit(m, s);
    if (f.ok) fit_rms.push_back(f.rms_m);
    return f;
  };
  const sensing::PairBuildResult pairs = sensing::build_calibration_pairs(records, fit, po);
  const sensing::CalibrationFitResult lin = sensing::fit_linear_calibration(pairs.pairs);
  // The quadratic form absorbs the gauges' quadratic non-linearity but has 28 unknowns per axis:
  // `auto` keeps it only if it predicts held-out pairs clearly better (5-fold cross-validation).
  sensing::CalibrationCrossValidation cv;
  if (o.fit != "linear" && lin.ok) cv = sensing::cross_validate_calibration(pairs.pairs);
  const bool quadratic = o.fit == "quadratic" || (o.fit == "auto" && cv.prefer_quadratic());
  const sensing::QuadraticFitResult quad =
      quadratic ? sensing::fit_quadratic_calibration(pairs.pairs) : sensing::QuadraticFitResult{};
  struct Chosen {
    bool ok;
    std::string error;
    geometry::Vec6 residual_rms, uncalibrated_rms, offset;
    double condition;
    geometry::Mat6 gain;
  };
  const Chosen r = quadratic ? Chosen{quad.ok,
                                      quad.error,
                                      quad.residual_rms,
                                      quad.uncalibrated_rms,
                                      quad.calibration.offset(),
                                      quad.condition,
                                      quad.calibration.gain()}
                             : Chosen{lin.ok,
                                      lin.error,
                                      lin.residual_rms,
                                      lin.uncalibrated_rms,
                                      lin.calibration.offset(),
                                      lin.condition,
                                      lin.calibration.gain()};
  json j;
  j["source"] = source;
  j["model"] = loaded ? "kirchhoff-loaded" : "kirchhoff";
  if (loaded) {
    j["rho_a"] = *rho_a;
    j["gravity_base"] = {(*gravity_base)(0), (*gravity_base)(1), (*gravity_base)(2)};
  }
  j["records"] = records.size();
  j["used"] = pairs.pairs.size();
  j["rejected"] = pairs.rejected;
  if (!pairs.reasons.empty()) j["first_rejections"] = pairs.reasons;
  for (const auto& [k, v] : extra.items()) j[k] = v;
  if (!fit_rms.empty()) {
    std::sort(fit_rms.begin(), fit_rms.end());
    j["fit_rms_mm_median"] = 1e3 * fit_rms[fit_rms.size() / 2];
  }
  if (!r.ok) {
    j["ok"] = false;
    j["error"] = r.error;
    std::cout << j.dump() << std::endl;
    std::cerr << "ftwire calibrate: " << r.error << "\n";
    return 1;
  }
  if (auto e = quadratic ? sensing::save_calibration(quad.calibration, o.out)
                         : sensing::save_calibration(lin.calibration, o.out))
    throw BadInput(*e);
  j["ok"] = true;
  j["type"] = quadratic ? "quadratic" : "linear";
  if (cv.ok) {
    j["cross_validation"] = {{"folds", cv.folds},
                             {"linear_rms", vec_json(cv.linear_rms)},
                             {"quadratic_rms", vec_json(cv.quadratic_rms)},
                             {"linear_score", cv.linear_score},
                             {"quadratic_score", cv.quadratic_score}};
  } else if (o.fit != "linear") {
    j["cross_validation"] = {{"error", cv.error}};
  }
  j["out"] = o.out;
  j["residual_rms"] = vec_json(r.residual_rms);
  j["uncalibrated_rms"] = vec_json(r.uncalibrated_rms);
  j["condition"] = r.condition;
  json g = json::array();
  for (int i = 0; i < 6; ++i) g.push_back(vec_json(r.gain.row(i).transpose()));
  j["gain"] = g;
  j["offset"] = vec_json(r.offset);
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << j.dump() << std::endl;

  static const char* kAxis[] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z"};
  std::ostringstream t;
  t << (quadratic ? "quadratic" : "linear") << " calibration from " << source << " (model "
    << (loaded ? "kirchhoff-loaded" : "kirchhoff") << "): " << pairs.pairs.size() << " of " << records.size()
    << " samples used (" << pairs.rejected << " rejected), condition " << std::setprecision(3) << r.condition
    << "\n  axis    unit    RMS before    RMS after\n";
  for (int i = 0; i < 6; ++i) {
    t << "  " << std::left << std::setw(7) << kAxis[i] << std::setw(8) << (i < 3 ? "N·m" : "N") << std::right
      << std::scientific << std::setprecision(3) << std::setw(11) << r.uncalibrated_rms(i) << std::setw(13)
      << r.residual_rms(i) << std::defaultfloat << "\n";
  }
  if (cv.ok) {
    t << "  5-fold cross-validation score (held-out, scale-free): linear " << std::setprecision(4)
      << cv.linear_score << ", quadratic " << cv.quadratic_score << "\n";
  }
  t << "  written to " << o.out << "\n";
  std::cerr << t.str();
  return 0;
}

std::function<int()> setup_calibrate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.description(
      "F/T calibration against the Kirchhoff model (thesis 4.2.1), linear or quadratic: --sim PRESET | "
      "--from "
      "CSV");
  app.add_option("--sim", o->sim_preset, "record from the in-process simulator with this wire preset");
  app.add_option("--from", o->from, "recorded CSV (sample, tau_x..f_z in the wire frame, m<k>_x/y/z)");
  app.add_option("--out", o->out, "calibration file to write (JSON, loaded by ftwire-sensing)");
  app.add_option("--record", o->record, "sim: also write the recorded samples as CSV (--from layout)");
  app.add_option("--samples", o->samples_text, "sim: configurations to record (default 150)");
  app.add_option("--seed", o->seed_text, "sim: seed of the world and of the random walk (default 1)");
  app.add_option("--average", o->average_text, "sim: sensor samples averaged at rest (default 20)");
  app.add_flag("--no-gravity", o->no_gravity, "sim: switch gravity off (the model's own assumption)");
  app.add_flag("--drift", o->drift, "sim: keep the sensor's bias drift (off by default: a tare's job)");
  app.add_option("--model", o->model_preset,
                 "wire model preset for the shape fit (default: the --sim preset)");
  app.add_option("--c", o->c_text, "wire model stiffness c1,c2,c3 (N·m²)");
  app.add_option("--length", o->length_text, "wire model length (m)");
  app.add_flag("--ordered", o->ordered, "markers are ordered from the base (e.g. shared/data)");
  app.add_option("--max-fit-rms", o->max_fit_rms_text, "reject shape fits above this RMS (mm, default 5)");
  app.add_option("--min-markers", o->min_markers_text, "reject samples with fewer markers (default 4)");
  app.add_option("--gravity", o->gravity_text,
                 "from: gravity gx,gy,gz in the base wire frame (m/s²): fit the gravity-loaded model");
  app.add_option("--rho-a", o->rho_a_text,
                 "wire line density for the loaded model (kg/m, default the preset's)");
  app.add_option("--fit", o->fit,
                 "calibration form: linear (6x6 + offset), quadratic (+ 21 products per axis), or auto "
                 "(the quadratic only if 5-fold cross-validation prefers it)")
      ->check(CLI::IsMember({"linear", "quadratic", "auto"}));
  app.add_flag("--gravity-free-fit", o->gravity_free_fit,
               "fit the gravity-free model even with gravity on (learns the weight into the calibration)");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire calibrate: " << e.what() << "\n";
      return 2;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("calibrate", setup_calibrate);

}  // namespace ftwire::cli
