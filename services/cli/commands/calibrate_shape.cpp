/// `ftwire calibrate-shape`: F/T calibration fitted in SHAPE space (issue #14, item 2): the
/// calibration (and optionally the wire's weight per length in the base wire frame, its length
/// and its torsional stiffness) minimising the marker error of the model shape of the
/// calibrated wrench, by Levenberg–Marquardt through the rod model's point Jacobians
/// (sensing/shape_calibration_fit.hpp, sensing/rod_shape_residual.hpp), started from the
/// wrench-space fit of `ftwire calibrate` on the same samples (or --init FILE).
///
///   ftwire calibrate-shape --from CSV --out FILE (--wire PRESET | --c c1,c2,c3 --length L)
///       [--range FIRST:LAST] [--fit linear|quadratic] [--start-form linear|quadratic] [--init FILE]
///       [--gravity gx,gy,gz --rho-a X] [--fit-gravity] [--fit-length] [--fit-torsion]
///       [--prior LAMBDA] [--huber-mm D] [--iterations N] [--points N] [--ordered]
///
/// Gravity: without --gravity and --fit-gravity the gravity-free model; --gravity g (m/s², BASE
/// WIRE frame) with --rho-a ρA (kg/m) the loaded model with the fixed weight ρA·g; --fit-gravity
/// identifies the weight per length w (N/m, base wire frame, one constant vector for the whole
/// recording: the base gripper does not turn) jointly with the calibration, starting from ρA·g
/// (or zero). The wrench-space start uses the model with the start weight (loaded shape fits of
/// sensing/loaded_model_wrench.hpp) or the gravity-free fits.
///
/// Output: FILE (a calibration file for `ftwire estimate --calibration` and ftwire-sensing, with
/// a "shape_fit" object: weight, g direction, ρA, L, c), and one JSON line on stdout
///   {"ok":true,"type":…,"samples":n,"used":n,"rms_mm_start":x,"rms_mm":x,"median_mm_start":x,
///    "median_mm":x,"iterations":n,"weight_n_m":[3]|null,"gravity_base":[3]|null,"rho_a":x|null,
///    "length":x,"c":[3],"seconds":x}
/// ("gravity_base" = 9.80665·w/|w| and "rho_a" = |w|/9.80665: pass them to
/// `ftwire estimate --backend loaded`). Progress on stderr. Exit 0 on success, 1 when the fit
/// fails, 2 on bad input (one line).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "commands/wire_options.hpp"
#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/calibration_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sensing/loaded_model_wrench.hpp"
#include "ftwire/sensing/rod_model_wrench.hpp"
#include "ftwire/sensing/rod_shape_residual.hpp"
#include "ftwire/sensing/shape_calibration_fit.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::cli {
namespace {

using wire_options::BadInput;
using wire_options::parse_int;
using wire_options::parse_list;
using wire_options::parse_number;

using geometry::Vec3;
using geometry::Vec6;
using nlohmann::ordered_json;

struct Options {
  std::string from, out, init, wire_preset, c_text, length_text, gravity_text, rho_a_text, range_text;
  std::string fit = "linear";
  std::string start_form;  ///< wrench-space start: linear or quadratic (default: as --fit)
  std::string prior_text = "0";
  std::string huber_text = "0";
  std::string iterations_text = "30";
  std::string points_text = "51";
  bool fit_gravity = false;
  bool fit_length = false;
  bool fit_torsion = false;
  bool ordered = false;
};

ordered_json vec_json(const Eigen::VectorXd& v) {
  ordered_json a = ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.from.empty()) throw BadInput("--from CSV is required");
  if (o.out.empty()) throw BadInput("--out FILE is required");
  const rod::WireParams params = wire_options::wire_params(o.wire_preset, o.c_text, o.length_text);

  Vec3 load0 = Vec3::Zero();  // start (or fixed) weight per length, N/m, base wire frame
  if (!o.gravity_text.empty()) {
    if (o.rho_a_text.empty()) throw BadInput("--gravity needs --rho-a X (kg/m)");
    const auto g = parse_list(o.gravity_text, "--gravity", 3);
    const double rho_a = parse_number(o.rho_a_text, "--rho-a");
    if (!(rho_a >= 0.0)) throw BadInput("--rho-a: must be >= 0 (kg/m)");
    load0 = rod::weight(rho_a, Vec3(g[0], g[1], g[2]));
  } else if (!o.rho_a_text.empty()) {
    throw BadInput("--rho-a is for --gravity");
  }
  estimation::SampleRanges range;
  if (auto e = estimation::SampleRanges::parse(o.range_text, range)) throw BadInput("--range: " + *e);
  sensing::ShapeCalibrationOptions so;
  so.quadratic = o.fit == "quadratic";
  so.prior_weight = parse_number(o.prior_text, "--prior");
  if (!(so.prior_weight >= 0.0)) throw BadInput("--prior: must be >= 0");
  so.huber_m = 1e-3 * parse_number(o.huber_text, "--huber-mm");
  if (!(so.huber_m >= 0.0)) throw BadInput("--huber-mm: must be >= 0 (mm)");
  so.max_iterations = parse_int(o.iterations_text, "--iterations", 0, 1000);
  so.wrench_scale = rod::denormalise(params, Vec6::Ones());
  sensing::RodShapeResidualOptions ro;
  ro.points = parse_int(o.points_text, "--points", 11, 2001);
  ro.load = o.fit_gravity;
  ro.length = o.fit_length;
  ro.torsion = o.fit_torsion;
  ro.fixed_load = load0;

  std::unique_ptr<sensing::Calibration> init;
  if (!o.init.empty()) {
    std::string error;
    init = sensing::load_calibration(o.init, error);
    if (!init) throw BadInput(error);
    if (init->type() != "linear" && init->type() != "quadratic")
      throw BadInput("--init: a linear or quadratic calibration is needed (got '" + init->type() + "')");
  }

  std::vector<sensing::CalibrationRecord> all;
  if (auto e = sensing::read_calibration_csv(o.from, all)) throw BadInput(*e);
  std::vector<sensing::CalibrationRecord> records;
  for (auto& r : all)
    if (range.contains(r.index)) records.push_back(std::move(r));
  if (records.empty()) throw BadInput("'" + o.from + "': no data rows in range");

  // 1. The wrench-space start: per-sample shape fits → pairs → least squares (ftwire calibrate).
  if (!init) {
    rod::FitOptions fo;
    fo.ordered = o.ordered;
    sensing::PairBuildOptions po;
    po.seed = sensing::PairBuildOptions::Seed::kRaw;
    sensing::ModelWrenchFn fit;
    if (load0.norm() > 0.0) {
      sensing::LoadedFitOptions lo;
      lo.ordered = o.ordered;
      lo.seed_fit = fo;
      const double g = load0.norm();
      fit = sensing::make_loaded_model_wrench(params, g / rod::kStandardGravity,
                                              load0 / g * rod::kStandardGravity, lo);
    } else {
      fit = sensing::make_rod_model_wrench(params, fo);
    }
    std::cerr << "calibrate-shape: wrench-space start from " << records.size() << " samples ...\n";
    const sensing::PairBuildResult pairs = sensing::build_calibration_pairs(records, fit, po);
    const bool start_quadratic = o.start_form.empty() ? so.quadratic : o.start_form == "quadratic";
    if (start_quadratic) {
      auto q = sensing::fit_quadratic_calibration(pairs.pairs);
      if (!q.ok) throw std::runtime_error(q.error);
      init = std::make_unique<sensing::QuadraticCalibration>(q.calibration);
    } else {
      auto l = sensing::fit_linear_calibration(pairs.pairs);
      if (!l.ok) throw std::runtime_error(l.error);
      init = std::make_unique<sensing::LinearCalibration>(l.calibration);
    }
    std::cerr << "calibrate-shape: wrench-space fit on " << pairs.pairs.size() << " pairs (" << pairs.rejected
              << " rejected)\n";
  }

  // 2. Shape space.
  std::vector<sensing::ShapeCalibrationSample> samples;
  for (const auto& r : records) {
    sensing::ShapeCalibrationSample s;
    s.raw = r.raw;
    for (const auto& m : r.markers)
      if (m.allFinite()) s.markers.push_back(m);
    samples.push_back(std::move(s));
  }
  so.progress = [](int it, double cost, double rms) {
    std::cerr << "calibrate-shape: iteration " << it << " cost " << std::setprecision(6) << cost
              << " marker RMS " << std::setprecision(4) << 1e3 * rms << " mm\n";
  };
  const Eigen::VectorXd phi0 = sensing::rod_phi_for(params, ro, load0);
  const sensing::ShapeResidualFn model = sensing::make_rod_shape_residual(params, ro);
  sensing::ShapeCalibrationResult res;
  if (init->type() == "quadratic") {
    if (!so.quadratic) throw BadInput("a quadratic start needs --fit quadratic");
    res = sensing::fit_shape_calibration(samples, dynamic_cast<const sensing::QuadraticCalibration&>(*init),
                                         phi0, model, so);
  } else {
    res = sensing::fit_shape_calibration(samples, dynamic_cast<const sensing::LinearCalibration&>(*init),
                                         phi0, model, so);
  }
  ordered_json j;
  if (!res.ok) {
    j["ok"] = false;
    j["error"] = res.error;
    std::cout << j.dump() << std::endl;
    std::cerr << "ftwire calibrate-shape: " << res.error << "\n";
    return 1;
  }
  rod::WireParams fitted;
  Vec3 load;
  sensing::rod_model_of(params, ro, res.phi, fitted, load);
  // Start error per sample, for the summary.
  std::vector<double> start_mm;
  std::vector<double> end_mm;
  {
    for (std::size_t k = 0; k < samples.size(); ++k) {
      if (std::isnan(res.sample_rms_m[k])) continue;
      end_mm.push_back(1e3 * res.sample_rms_m[k]);
      const auto r = model(init->apply(samples[k].raw), phi0, samples[k].markers, false);
      if (r.ok)
        start_mm.push_back(1e3 *
                           std::sqrt(r.r.squaredNorm() / static_cast<double>(samples[k].markers.size())));
    }
  }
  const auto s0 = estimation::summarise_errors(start_mm);
  const auto s1 = estimation::summarise_errors(end_mm);
  if (auto e = res.quadratic ? sensing::save_calibration(res.quadratic_calibration, o.out)
                             : sensing::save_calibration(res.linear, o.out))
    throw BadInput(*e);
  const bool loaded = load.norm() > 0.0;
  ordered_json shape_fit;
  shape_fit["source"] = o.from;
  shape_fit["range"] = o.range_text;
  shape_fit["weight_n_m"] = loaded ? vec_json(load) : ordered_json(nullptr);
  shape_fit["gravity_base"] =
      loaded ? vec_json(load.normalized() * rod::kStandardGravity) : ordered_json(nullptr);
  shape_fit["rho_a"] = loaded ? ordered_json(load.norm() / rod::kStandardGravity) : ordered_json(nullptr);
  shape_fit["length"] = fitted.L;
  shape_fit["c"] = vec_json(fitted.c);
  shape_fit["prior"] = so.prior_weight;
  shape_fit["huber_mm"] = 1e3 * so.huber_m;
  shape_fit["rms_mm"] = 1e3 * res.rms_m;
  {
    // Add the shape-fit facts to the calibration file (load_calibration ignores unknown keys).
    std::ifstream in(o.out);
    std::stringstream text;
    text << in.rdbuf();
    ordered_json file = ordered_json::parse(text.str(), nullptr, false);
    if (!file.is_discarded()) {
      file["shape_fit"] = shape_fit;
      std::ofstream f(o.out);
      f << file.dump(2) << '\n';
      if (!f) throw BadInput("--out: write to '" + o.out + "' failed");
    }
  }
  j["ok"] = true;
  j["type"] = res.quadratic ? "quadratic" : "linear";
  j["out"] = o.out;
  j["samples"] = samples.size();
  j["used"] = res.used;
  j["rms_mm_start"] = 1e3 * res.initial_rms_m;
  j["rms_mm"] = 1e3 * res.rms_m;
  j["median_mm_start"] = s0.median;
  j["median_mm"] = s1.median;
  j["p90_mm"] = s1.p90;
  j["iterations"] = res.iterations;
  j["weight_n_m"] = shape_fit["weight_n_m"];
  j["gravity_base"] = shape_fit["gravity_base"];
  j["rho_a"] = shape_fit["rho_a"];
  j["length"] = fitted.L;
  j["c"] = vec_json(fitted.c);
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << j.dump() << std::endl;
  return 0;
}

std::function<int()> setup_calibrate_shape(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.description("F/T calibration fitted in shape space (marker error through the rod model), issue #14");
  app.add_option("--from", o->from, "recording CSV (shared/data layout)");
  app.add_option("--out", o->out, "calibration file to write");
  app.add_option("--range", o->range_text,
                 "only samples with index in FIRST:LAST (inclusive; several: A:B,C:D)");
  app.add_option("--wire", o->wire_preset, "wire model preset (c, L)");
  app.add_option("--c", o->c_text, "wire stiffness c1,c2,c3 (N·m²)");
  app.add_option("--length", o->length_text, "wire length L (m)");
  app.add_option("--init", o->init, "start calibration (default: the wrench-space fit on the same samples)");
  app.add_option("--fit", o->fit, "calibration form: linear or quadratic")
      ->check(CLI::IsMember({"linear", "quadratic"}));
  app.add_option(
         "--start-form", o->start_form,
         "form of the wrench-space start: linear or quadratic (default: as --fit; a linear start of a "
         "quadratic fit has zero quadratic terms, which --prior then pulls towards)")
      ->check(CLI::IsMember({"linear", "quadratic"}));
  app.add_option("--gravity", o->gravity_text,
                 "gravity gx,gy,gz in the base wire frame (m/s²): fixed or start");
  app.add_option("--rho-a", o->rho_a_text, "line density with --gravity (kg/m)");
  app.add_flag("--fit-gravity", o->fit_gravity, "identify the weight per length (base wire frame) jointly");
  app.add_flag("--fit-length", o->fit_length, "identify the wire length jointly");
  app.add_flag("--fit-torsion", o->fit_torsion, "identify the torsional stiffness c1 jointly");
  app.add_option("--prior", o->prior_text, "weight of the pull towards the start calibration (default 0)");
  app.add_option("--huber-mm", o->huber_text,
                 "Huber threshold on a sample's marker RMS (mm, default 0 = off)");
  app.add_option("--iterations", o->iterations_text, "Levenberg–Marquardt iterations (default 30)");
  app.add_option("--points", o->points_text, "model centreline points for the closest points (default 51)");
  app.add_flag("--ordered", o->ordered, "markers ordered from the base (wrench-space start's shape fits)");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire calibrate-shape: " << e.what() << "\n";
      return 2;
    } catch (const std::runtime_error& e) {
      std::cerr << "ftwire calibrate-shape: " << e.what() << "\n";
      return 1;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("calibrate-shape", setup_calibrate_shape);

}  // namespace ftwire::cli
