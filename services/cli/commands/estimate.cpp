/// `ftwire estimate`: how right is the shape estimated from the F/T alone? One evaluation for
/// every shape backend on a recording in the shared/data layout (issue #14, item 1).
///
///   ftwire estimate --from CSV --backend analytic|loaded|learned|mean [--model FILE]
///                   [--mean-of CSV [--mean-range FIRST:LAST]]
///                   [--calibration FILE] [--wire PRESET | --c c1,c2,c3 --length L]
///                   [--gravity gx,gy,gz --rho-a X] [--range FIRST:LAST] [--points M] [--out FILE]
///
/// Per sample: the recorded wrench w (tau_x..f_z, N·m and N, base wire frame, the sensor output
/// without ftwire's calibration) → a = calibration(w) (identity without --calibration) → the
/// backend's centreline (M ≥ 200 points, base wire frame, m) → error = RMS over the sample's
/// finite markers of the distance from each marker to the closest point of that polyline
/// (estimation/polyline_distance.hpp). The backends: `analytic` the gravity-free Kirchhoff rod,
/// `loaded` the rod under its weight ρA·g with g the constant --gravity (m/s², BASE WIRE frame)
/// and ρA = --rho-a (kg/m), `learned` a model of `ftwire learn train` (--model FILE; it carries its
/// wire parameters and, for the hybrid, its physics backend; --calibration must be the one it was
/// trained with; unavailable, exit 2, in a build without LibTorch), `mean` the null model: one
/// fixed shape whatever the wrench, the pointwise mean of the curve points p0..p<m−1> of
/// --mean-of CSV (the rows in --mean-range, e.g. the training samples), resampled to M points at
/// equal arc length (estimation/fixed_shape_backend.hpp; what a learned model must beat; like
/// `learned`, only in a build with LibTorch, whose training-data reader it uses).
///
/// --range FIRST:LAST keeps the rows whose `sample` index is in [FIRST, LAST] (e.g. 755:942 for
/// the out-of-sample block of shared/data/nitinol-2mm-820; several ranges: 0:150,302:754). --out writes one
/// CSV row per sample: sample, ok, error_mm, the calibrated a (a_tau_x..a_f_z), and the estimated points
/// (e0_x..e<M−1>_z, m, base wire frame; nan when the sample failed).
///
/// A sample fails (counted, named with its reason) when its wrench is not finite, when the
/// recording's `state_flags` column marks its wire state invalid (estimation/wire_state_flags.hpp:
/// spike, stale, saturated…; advisory flags such as uncalibrated do not count), when the backend
/// finds no shape or when it has no finite marker (occluded markers are left out of the RMS).
///
/// Output: a human summary on stderr, a line on stderr per failed sample ("sample <i>: why"),
/// and as the last stdout line exactly
///   {"samples":n,"failed":k,"median_mm":x,"mean_mm":x,"p90_mm":x,"max_mm":x,"seconds":x}
/// (n samples in range, k of them failed; statistics over the n − k others, null if none;
/// p90 by linear interpolation between order statistics). Exit 0 when at least one sample was
/// estimated, 1 when all failed, 2 on bad input (one line on stderr).
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "commands/wire_options.hpp"
#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/estimation/fixed_shape_backend.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/estimation/sample_ranges.hpp"
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/polyline.hpp"
#ifdef FTWIRE_HAVE_LEARNING
#include "ftwire/learning/learned_backend.hpp"
#include "ftwire/learning/training_data.hpp"
#endif
#include "ftwire/rod/load.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::cli {
namespace {

using wire_options::BadInput;
using wire_options::parse_list;
using wire_options::parse_number;

struct Options {
  std::string from;
  std::string backend;
  std::string model_file;
  std::string mean_of;
  std::string mean_range_text;
  std::string calibration;
  std::string wire_preset;
  std::string c_text;
  std::string length_text;
  std::string gravity_text;
  std::string rho_a_text;
  std::string range_text;
  std::string points_text = "200";
  std::string out;
};

rod::WireParams wire_params(const Options& o) {
  return wire_options::wire_params(o.wire_preset, o.c_text, o.length_text);
}

#ifdef FTWIRE_HAVE_LEARNING
/// The null model of --backend mean: the pointwise mean of the curve points of `o.mean_of` (rows
/// in --mean-range), resampled to `points` at equal arc length.
std::unique_ptr<estimation::ShapeBackend> mean_shape_backend(const Options& o, const rod::WireParams& params,
                                                             int points) {
  estimation::SampleRanges range;
  if (auto e = estimation::SampleRanges::parse(o.mean_range_text, range))
    throw BadInput("--mean-range: " + *e);
  std::map<std::int64_t, std::vector<geometry::Vec3>> curves;
  if (auto e = learning::read_curve_points(o.mean_of, curves)) throw BadInput("--mean-of: " + *e);
  std::vector<geometry::Vec3> mean;
  std::size_t n = 0;
  for (const auto& [index, pts] : curves) {
    if (!range.contains(index)) continue;
    if (mean.empty()) mean.assign(pts.size(), geometry::Vec3::Zero());
    bool finite = true;
    for (const auto& x : pts) finite = finite && x.allFinite();
    if (!finite) continue;  // a sample whose curve fit failed
    for (std::size_t k = 0; k < pts.size(); ++k) mean[k] += pts[k];
    ++n;
  }
  if (n == 0)
    throw BadInput("--mean-of: '" + o.mean_of + "': no sample with finite curve points" +
                   (o.mean_range_text.empty() ? "" : " in --mean-range " + o.mean_range_text));
  for (auto& x : mean) x /= static_cast<double>(n);
  std::string error;
  const auto resampled = geometry::resample_equal_arc(mean, points, error);
  if (!resampled) throw BadInput("--mean-of: the mean shape: " + error);
  std::cerr << "ftwire estimate: mean shape of " << n << " samples of " << o.mean_of << "\n";
  return std::make_unique<estimation::FixedShapeBackend>(*resampled, params);
}
#endif

/// Number or null for the JSON summary.
nlohmann::ordered_json number_or_null(bool have, double v) {
  return have ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

int run(const Options& o) {
  const auto t0 = std::chrono::steady_clock::now();
  if (o.from.empty()) throw BadInput("--from CSV is required");
  if (o.backend.empty()) throw BadInput("--backend is required: analytic, loaded, learned or mean");
  if (o.backend != "analytic" && o.backend != "loaded" && o.backend != "learned" && o.backend != "mean")
    throw BadInput("--backend: unknown backend '" + o.backend +
                   "' (expected: analytic, loaded, learned, mean)");
  const bool learned = o.backend == "learned";
  const bool mean = o.backend == "mean";
  if (mean) {
    if (o.mean_of.empty())
      throw BadInput("--backend mean needs --mean-of CSV (the training samples' curves)");
#ifndef FTWIRE_HAVE_LEARNING
    throw BadInput(
        "--backend mean: not available in this build (configured without LibTorch: FTWIRE_WITH_TORCH=OFF)");
#endif
  } else if (!o.mean_of.empty() || !o.mean_range_text.empty()) {
    throw BadInput("--mean-of/--mean-range are for --backend mean");
  }
  if (learned) {
    if (o.model_file.empty()) throw BadInput("--backend learned needs --model FILE (ftwire learn train)");
#ifndef FTWIRE_HAVE_LEARNING
    throw BadInput(
        "--backend learned: not available in this build (configured without LibTorch: "
        "FTWIRE_WITH_TORCH=OFF)");
#endif
    if (!o.wire_preset.empty() || !o.c_text.empty() || !o.length_text.empty())
      throw BadInput("--wire/--c/--length: a learned model carries its wire parameters");
  } else if (!o.model_file.empty()) {
    throw BadInput("--model is for --backend learned");
  }
  rod::WireParams params;
  if (!learned) params = wire_params(o);
  estimation::SampleRanges range;
  if (auto e = estimation::SampleRanges::parse(o.range_text, range)) throw BadInput("--range: " + *e);
  const double points_d = parse_number(o.points_text, "--points");
  if (std::floor(points_d) != points_d || points_d < 200 || points_d > 100000)
    throw BadInput("--points: must be an integer in [200, 100000] (got '" + o.points_text + "')");

  estimation::ShapeOptions so;
  so.points = static_cast<int>(points_d);
  so.stability = false;  // the shape is what is measured; the stability test costs 5–10× more
  so.self_intersection = false;
  if (o.backend == "loaded") {
    if (o.gravity_text.empty() || o.rho_a_text.empty())
      throw BadInput(
          "--backend loaded needs --gravity gx,gy,gz (m/s², base wire frame) and --rho-a X (kg/m)");
    const auto g = parse_list(o.gravity_text, "--gravity", 3, "components gx,gy,gz (m/s², base wire frame)");
    so.gravity_base = geometry::Vec3(g[0], g[1], g[2]);
    so.line_density_kg_m = parse_number(o.rho_a_text, "--rho-a");
    if (!(so.line_density_kg_m >= 0.0)) throw BadInput("--rho-a: must be >= 0 (kg/m)");
  } else if (!learned && (!o.gravity_text.empty() || !o.rho_a_text.empty())) {
    throw BadInput("--gravity/--rho-a are for --backend loaded");
  }
  std::string error;
  std::unique_ptr<estimation::ShapeBackend> backend;
  if (learned) {
#ifdef FTWIRE_HAVE_LEARNING
    if (!o.gravity_text.empty() || !o.rho_a_text.empty())
      throw BadInput("--gravity/--rho-a: a learned model carries its physics backend");
    auto lb = learning::LearnedBackend::load(o.model_file, so, error);
    if (!lb) throw BadInput(error);
    if (auto e = learning::check_calibration(lb->learned().metadata(), o.calibration)) throw BadInput(*e);
    params = lb->params();
    backend = std::move(lb);
#endif
  } else if (mean) {
#ifdef FTWIRE_HAVE_LEARNING
    backend = mean_shape_backend(o, params, so.points);
#endif
  } else {
    backend = estimation::make_backend(o.backend, params, so, error);
  }
  if (!backend) throw BadInput(error);

  std::unique_ptr<sensing::Calibration> calibration;
  if (!o.calibration.empty()) {
    calibration = sensing::load_calibration(o.calibration, error);
    if (!calibration) throw BadInput(error);
  }

  std::vector<sensing::CalibrationRecord> all;
  if (auto e = sensing::read_calibration_csv(o.from, all)) throw BadInput(*e);
  std::vector<sensing::CalibrationRecord> records;
  for (auto& r : all)
    if (range.contains(r.index)) records.push_back(std::move(r));
  if (records.empty())
    throw BadInput("'" + o.from + "': no data rows" +
                   (o.range_text.empty() ? "" : " in --range " + o.range_text));

  std::ofstream out;
  if (!o.out.empty()) {
    out.open(o.out);
    if (!out) throw BadInput("--out: cannot write '" + o.out + "'");
    out << "sample,ok,error_mm,a_tau_x,a_tau_y,a_tau_z,a_f_x,a_f_y,a_f_z";
    for (int k = 0; k < so.points; ++k) out << ",e" << k << "_x,e" << k << "_y,e" << k << "_z";
    out << '\n' << std::setprecision(9);
  }

  std::vector<double> errors_mm;
  errors_mm.reserve(records.size());
  std::size_t failed = 0;
  for (const auto& rec : records) {
    const geometry::Vec6 a = calibration ? calibration->apply(rec.raw) : rec.raw;
    std::string why;
    estimation::ShapeEstimate shape;
    estimation::MarkerError me;
    if (!rec.raw.allFinite()) {
      why = "recorded wrench is not finite";
    } else if (!estimation::wire_flags::is_valid(rec.state_flags)) {
      // A recording's state_flags: the sensing pipeline said this wrench is unfit (spike, stale…).
      why =
          "recorded wire state flagged invalid (" + estimation::wire_flags::to_string(rec.state_flags) + ")";
    } else if (!a.allFinite()) {
      why = "calibrated wrench is not finite";
    } else {
      shape = backend->estimate(a);
      if (!shape.ok) {
        why = "backend: " + shape.error;
      } else {
        me = estimation::marker_error(shape.points, rec.markers);
        if (!me.ok) why = me.error;
      }
    }
    if (!why.empty()) {
      ++failed;
      std::cerr << "ftwire estimate: sample " << rec.index << ": " << why << "\n";
    } else {
      errors_mm.push_back(1e3 * me.rms_m);
    }
    if (out.is_open()) {
      const bool ok = why.empty();
      out << rec.index << ',' << (ok ? 1 : 0) << ',';
      if (ok)
        out << 1e3 * me.rms_m;
      else
        out << "nan";
      for (int i = 0; i < 6; ++i) out << ',' << a(i);
      for (int k = 0; k < so.points; ++k) {
        for (int d = 0; d < 3; ++d) {
          out << ',';
          if (ok)
            out << shape.points[static_cast<std::size_t>(k)](d);
          else
            out << "nan";
        }
      }
      out << '\n';
    }
  }
  if (out.is_open()) {
    out.flush();
    if (!out) throw BadInput("--out: write to '" + o.out + "' failed");
  }

  const estimation::ErrorSummary s = estimation::summarise_errors(errors_mm);
  const bool have = s.count > 0;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ostringstream t;
  t << "ftwire estimate: backend " << o.backend << " (model " << backend->model()
    << ", c = " << params.c.transpose() << " N·m², L = " << params.L << " m";
  if (o.backend == "loaded")
    t << ", rho_a = " << so.line_density_kg_m << " kg/m, g_base = " << so.gravity_base.transpose() << " m/s²";
  t << "), calibration " << (o.calibration.empty() ? "none" : o.calibration) << ", " << records.size()
    << " samples from " << o.from << (o.range_text.empty() ? "" : " [" + o.range_text + "]") << ", " << failed
    << " failed\n";
  if (have)
    t << std::fixed << std::setprecision(2) << "  marker RMS error (mm): median " << s.median << ", mean "
      << s.mean << ", p90 " << s.p90 << ", max " << s.max << "\n";
  std::cerr << t.str();

  nlohmann::ordered_json j;
  j["samples"] = records.size();
  j["failed"] = failed;
  j["median_mm"] = number_or_null(have, s.median);
  j["mean_mm"] = number_or_null(have, s.mean);
  j["p90_mm"] = number_or_null(have, s.p90);
  j["max_mm"] = number_or_null(have, s.max);
  j["seconds"] = seconds;
  std::cout << j.dump() << std::endl;
  return have ? 0 : 1;
}

std::function<int()> setup_estimate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  app.description(
      "shape from the recorded F/T alone against the recorded markers: RMS marker-to-centreline error per "
      "sample (shared/data layout)");
  app.add_option("--from", o->from, "recording CSV (sample, tau_x..f_z in the base wire frame, m<k>_x/y/z)");
  app.add_option("--backend", o->backend,
                 "shape backend: analytic (gravity-free), loaded (with weight), learned, mean (null model)");
  app.add_option("--model", o->model_file, "learned backend: model file");
  app.add_option("--mean-of", o->mean_of, "mean backend: CSV whose curve points p<k>_x/y/z are averaged");
  app.add_option("--mean-range", o->mean_range_text,
                 "mean backend: only rows of --mean-of with index in FIRST:LAST (several: A:B,C:D)");
  app.add_option("--calibration", o->calibration, "calibration file (ftwire calibrate); default none");
  app.add_option("--wire", o->wire_preset, "wire model preset (c, L), e.g. nitinol-2mm-820");
  app.add_option("--c", o->c_text, "wire stiffness c1,c2,c3 (N·m²)");
  app.add_option("--length", o->length_text, "wire length L (m)");
  app.add_option("--gravity", o->gravity_text, "loaded: gravity gx,gy,gz in the base wire frame (m/s²)");
  app.add_option("--rho-a", o->rho_a_text, "loaded: line density of the wire (kg/m)");
  app.add_option("--range", o->range_text,
                 "only samples with index in FIRST:LAST (inclusive; several: A:B,C:D)");
  app.add_option("--points", o->points_text,
                 "centreline points of the estimated shape (>= 200, default 200)");
  app.add_option("--out", o->out, "per-sample CSV: sample, ok, error_mm, calibrated a, estimated points");
  return [o]() -> int {
    try {
      return run(*o);
    } catch (const BadInput& e) {
      std::cerr << "ftwire estimate: " << e.what() << "\n";
      return 2;
    }
  };
}

}  // namespace

FTWIRE_COMMAND("estimate", setup_estimate);

}  // namespace ftwire::cli
