/// shape_accuracy: accuracy of the live wire shape (sensed wrench → analytic Kirchhoff shape)
/// against the simulator's ground truth, per wire preset, gravity on, with and without a linear
/// calibration. In-process: sim::World (raw sensor model: gripper weight, bias, cross-talk,
/// quadratic non-linearity, noise, drift, spikes) → sensing pipeline (service settings: mounting
/// frame, gripper weight, tare bias, Butterworth 20 Hz at 100 Hz) → estimation::AnalyticBackend
/// (what ftwire-shape runs: nominal c and L of the preset, no gravity, no rest curvature, 41
/// points) — no DDS.
///
/// Per preset: a calibration (6×6 gain + offset; and, as a column of its own, the offset alone
/// with the gain fixed to I: o = mean of a_fit − w) is fitted as `ftwire calibrate --sim` does (rod shape fit
/// to the mocap markers of `--cal` random stable configurations, gravity on, seed 1); then `--eval` other
/// random stable configurations (seed 2) are visited and, at rest, the shape is estimated from one pipeline
/// sample (what ftwire-shape sees per WireState), uncalibrated and calibrated. Error of one configuration:
/// RMS over the 41 points t_k = k·L/40 of |p_est(t_k) − p_true(t_k)| (mm). Prints mean and max over
/// configurations, from one sample and from the mean of 20 samples at rest (sensor noise ÷ √20), plus the
/// truth wrench fed to the model ("model only": what gravity and rest curvature alone cost).
/// The last three columns ("loaded: ...") feed the same wrenches into estimation::LoadedBackend
/// (gravity-loaded model: the preset's ρA, gravity in the base wire frame from the world's base
/// pose, still no rest curvature): the true wrench, and the mean of 20 samples uncalibrated and
/// calibrated (the same calibration, fitted with the gravity-free model as `ftwire calibrate
/// --gravity-free-fit`). The column "loaded m20: cal(loaded)" uses a calibration fitted with the
/// gravity-aware model wrench (sensing/loaded_model_wrench.hpp: loaded rod fitted to the markers,
/// as `ftwire calibrate --sim` does with gravity on) and the loaded backend; "loaded m20: quad(loaded)"
/// the quadratic calibration fitted to the same pairs (`ftwire calibrate --model quadratic`), which
/// absorbs the sensor's quadratic gauge non-linearity.
///
/// Bias drift is off by default in both runs (as `ftwire calibrate`: a random walk of the bias is
/// a tare's job, not a calibration's); `--drift 1` keeps it in the evaluation run.
///
/// Usage: shape_accuracy [--cal N] [--eval N] [--preset NAME] [--drift 0|1]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/sensing/calibration_fit.hpp"
#include "ftwire/sensing/loaded_model_wrench.hpp"
#include "ftwire/sensing/rod_model_wrench.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/recording.hpp"

namespace {
namespace sensing = ftwire::sensing;
namespace sim = ftwire::sim;
using ftwire::geometry::Vec3;
using ftwire::geometry::Vec6;

struct Stats {
  std::vector<double> v;
  [[nodiscard]] double mean() const {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? std::nan("") : s / static_cast<double>(v.size());
  }
  [[nodiscard]] double max() const {
    return v.empty() ? std::nan("") : *std::max_element(v.begin(), v.end());
  }
};

double rms_mm(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size() || a.empty()) return std::nan("");
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).squaredNorm();
  return 1e3 * std::sqrt(s / static_cast<double>(a.size()));
}

sim::WorldConfig world(const std::string& preset, std::uint64_t seed, bool calibration_run, bool drift) {
  sim::WorldConfig wc = sim::WorldConfig::from_preset(preset);
  wc.seed = seed;
  if (calibration_run) wc.sensor = wc.sensor.calibration();
  if (!drift) wc.sensor.drift_std.setZero();
  wc.arm.max_linear_speed = 0.2;
  wc.arm.max_angular_speed = 1.5;
  return wc;
}

sensing::PipelineConfig service_pipeline(const sim::WorldConfig& wc) {
  sensing::PipelineConfig pc = sim::pipeline_config_for(wc.sensor, wc.gravity);
  pc.filter.type = sensing::FilterType::kButterworth2;
  pc.filter.cutoff_hz = 20.0;
  pc.filter.rate_hz = wc.sensor.rate_hz;
  return pc;
}

}  // namespace

int main(int argc, char** argv) {
  int n_cal = 80;
  int n_eval = 60;
  std::string only;
  bool drift = false;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--cal")) {
      n_cal = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--eval")) {
      n_eval = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--drift")) {
      drift = std::atoi(argv[i + 1]) != 0;
    } else if (!std::strcmp(argv[i], "--preset")) {
      only = argv[i + 1];
    } else {
      std::fprintf(stderr, "usage: shape_accuracy [--cal N] [--eval N] [--preset NAME] [--drift 0|1]\n");
      return 2;
    }
  }
  if (n_cal < 7 || n_eval < 1) {
    std::fprintf(stderr, "shape_accuracy: --cal must be >= 7 and --eval >= 1\n");
    return 2;
  }
  std::printf(
      "shape accuracy vs simulator truth, gravity on, bias drift %s; RMS along the wire (41 points), mm\n",
      drift ? "on" : "off");
  std::printf(
      "%-16s %5s %9s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s | %-15s "
      "| %4s | "
      "%s\n",
      "preset", "eval", "cal used", "1 sample: raw", "1 sample: cal", "mean 20: raw", "mean 20: cal",
      "mean 20: offset", "model only", "loaded: model", "loaded m20: raw", "loaded m20: cal",
      "loaded m20: cal(loaded)", "loaded m20: quad(loaded)", "used", "s");
  std::printf("%-32s | (mean / max mm, over configurations)\n", "");
  for (const auto& preset : sim::wire_presets()) {
    if (!only.empty() && preset.name != only) continue;
    const auto t0 = std::chrono::steady_clock::now();
    ftwire::rod::WireParams model;
    model.c = preset.wire.c;
    model.L = preset.wire.L;
    model.radius = preset.wire.radius;

    // 1. Calibration, as `ftwire calibrate --sim PRESET` (gravity on).
    std::string cal_note;
    std::optional<sensing::LinearCalibration> cal;
    std::optional<sensing::LinearCalibration> cal_offset;      // gain fixed to I: o = mean(a_fit − w)
    std::optional<sensing::LinearCalibration> cal_loaded;      // fitted with the loaded model wrench
    std::optional<sensing::QuadraticCalibration> quad_loaded;  // quadratic, same pairs
    std::string cv_note;  // what `ftwire calibrate --model auto` would choose
    std::size_t used = 0;
    std::size_t used_loaded = 0;
    {
      const sim::WorldConfig wc = world(preset.name, 1, true, false);
      sim::World w(wc);
      sensing::Pipeline p(service_pipeline(wc));
      sim::SimRecordOptions o;
      o.samples = n_cal;
      o.seed = 1;
      const auto rec = sim::record_sim(w, p, model, o);
      if (!rec.ok) {
        cal_note = rec.error;
      } else {
        std::vector<sensing::CalibrationRecord> records;
        for (const auto& r : rec.records) records.push_back(r.record);
        const auto pairs = sensing::build_calibration_pairs(records, sensing::make_rod_model_wrench(model));
        used = pairs.pairs.size();
        if (!pairs.pairs.empty()) {
          Vec6 mean_offset = Vec6::Zero();
          for (const auto& pr : pairs.pairs) mean_offset += pr.model - pr.raw;
          cal_offset = sensing::LinearCalibration(ftwire::geometry::Mat6::Identity(),
                                                  mean_offset / static_cast<double>(used));
        }
        const auto fit = sensing::fit_linear_calibration(pairs.pairs);
        if (fit.ok) {
          cal = fit.calibration;
        } else {
          cal_note = fit.error;
        }
        const auto lpairs = sensing::build_calibration_pairs(
            records, sensing::make_loaded_model_wrench(model, preset.wire.rho_a, w.gravity_base()));
        used_loaded = lpairs.pairs.size();
        const auto lfit = sensing::fit_linear_calibration(lpairs.pairs);
        if (lfit.ok) {
          cal_loaded = lfit.calibration;
        } else {
          cal_note += (cal_note.empty() ? "" : "; ") + std::string("loaded: ") + lfit.error;
        }
        const auto qfit = sensing::fit_quadratic_calibration(lpairs.pairs);
        const auto cv = sensing::cross_validate_calibration(lpairs.pairs);
        if (cv.ok) {
          char buf[128];
          std::snprintf(buf, sizeof buf, "  cv score linear %.4f quadratic %.4f -> %s", cv.linear_score,
                        cv.quadratic_score, cv.prefer_quadratic() ? "quadratic" : "linear");
          cv_note = buf;
        }
        if (qfit.ok) {
          quad_loaded = qfit.calibration;
        } else {
          cal_note += (cal_note.empty() ? "" : "; ") + std::string("quadratic: ") + qfit.error;
        }
      }
    }
    // 2. Evaluation on other configurations.
    const sim::WorldConfig wc = world(preset.name, 2, false, drift);
    sim::World w(wc);
    sensing::Pipeline p(service_pipeline(wc));
    sim::SimRecordOptions o;
    o.samples = n_eval;
    o.average = 20;
    o.seed = 2;
    const auto rec = sim::record_sim(w, p, model, o);
    if (!rec.ok) {
      std::printf("%-16s evaluation failed: %s\n", preset.name.c_str(), rec.error.c_str());
      continue;
    }
    ftwire::estimation::ShapeOptions so;
    so.points = wc.truth_points;
    std::string error;
    auto backend = ftwire::estimation::make_backend("analytic", model, so, error);
    if (!backend) {
      std::fprintf(stderr, "shape_accuracy: %s\n", error.c_str());
      return 2;
    }
    ftwire::estimation::ShapeOptions lo = so;
    lo.line_density_kg_m = preset.wire.rho_a;
    lo.gravity_base = w.gravity_base();
    auto loaded = ftwire::estimation::make_backend("loaded", model, lo, error);
    if (!loaded) {
      std::fprintf(stderr, "shape_accuracy: %s\n", error.c_str());
      return 2;
    }
    Stats raw, calibrated, raw_avg, cal_avg, off_avg, truth, l_truth, l_raw_avg, l_cal_avg, l_lcal_avg,
        l_quad;
    int failed = 0;
    auto add = [&](Stats& st, const Vec6& a, const std::vector<Vec3>& truth_points,
                   ftwire::estimation::ShapeBackend* be = nullptr) {
      const auto e = (be != nullptr ? be : backend.get())->estimate(a);
      if (e.ok) {
        st.v.push_back(rms_mm(e.points, truth_points));
      } else {
        ++failed;
      }
    };
    for (const auto& r : rec.records) {
      add(raw, r.last, r.truth_points);
      add(raw_avg, r.record.raw, r.truth_points);
      if (cal) {
        add(calibrated, cal->apply(r.last), r.truth_points);
        add(cal_avg, cal->apply(r.record.raw), r.truth_points);
      }
      if (cal_offset) add(off_avg, cal_offset->apply(r.record.raw), r.truth_points);
      const auto e_truth = backend->estimate(r.truth_a);
      if (e_truth.ok) truth.v.push_back(rms_mm(e_truth.points, r.truth_points));
      add(l_truth, r.truth_a, r.truth_points, loaded.get());
      add(l_raw_avg, r.record.raw, r.truth_points, loaded.get());
      if (cal) add(l_cal_avg, cal->apply(r.record.raw), r.truth_points, loaded.get());
      if (cal_loaded) add(l_lcal_avg, cal_loaded->apply(r.record.raw), r.truth_points, loaded.get());
      if (quad_loaded) add(l_quad, quad_loaded->apply(r.record.raw), r.truth_points, loaded.get());
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "%-16s %5zu %4zu/%-4d | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / "
        "%6.1f | "
        "%6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | "
        "%4zu | "
        "%.0f",
        preset.name.c_str(), rec.records.size(), used, n_cal, raw.mean(), raw.max(), calibrated.mean(),
        calibrated.max(), raw_avg.mean(), raw_avg.max(), cal_avg.mean(), cal_avg.max(), off_avg.mean(),
        off_avg.max(), truth.mean(), truth.max(), l_truth.mean(), l_truth.max(), l_raw_avg.mean(),
        l_raw_avg.max(), l_cal_avg.mean(), l_cal_avg.max(), l_lcal_avg.mean(), l_lcal_avg.max(),
        l_quad.mean(), l_quad.max(), used_loaded, secs);
    if (failed > 0) std::printf("  (%d estimates failed)", failed);
    if (!cal_note.empty()) std::printf("  (no calibration: %s)", cal_note.c_str());
    std::printf("  snaps %d%s\n", rec.snaps, cv_note.c_str());
    std::fflush(stdout);
  }
  return 0;
}
