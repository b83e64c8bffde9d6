/// identification_study: produces the measured tables of common/identification/README.md.
///   probe            model timing and cost sanity at the true parameters
///   compare [R]      differential vs absolute: error against samples and noise, time
///   table [R]        error against number of samples for the Nitinol presets (absolute cost)
///   sim [R [V [P]]]  the same from simulator samples (gravity, sensor noise, sensing pipeline),
///                    both costs, gravity-free and loaded model; R = seeds 1..R, V = variants
///                    (all, or a comma list of a, a-g, a-go, a-gl, d, d-g), P = one preset
///   sim-ideal [R]    simulator with an ideal sensor and the true wrench (model consistency)
/// R = repetitions (different trajectory seeds) per cell, reported as median and max.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftwire/identification/absolute_cost.hpp"
#include "ftwire/identification/differential_cost.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/identification/excitation.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sensing/pipeline_config.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/world.hpp"
#include "synthetic.hpp"

using namespace ftwire;
using namespace ftwire::identification;
namespace syn = ftwire::identification::testing;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Cell {
  std::vector<double> err;
  std::vector<double> seconds;
  int converged = 0;
  int failed = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double maxv(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

Cell run_cell(const syn::Preset& preset, CostKind kind, int n, double noise_scale, int repeats, bool round) {
  Cell cell;
  const rod::WireParams truth = syn::params_of(preset);
  for (int r = 0; r < repeats; ++r) {
    const auto traj = syn::make_trajectory(truth, n, 1000 + static_cast<std::uint64_t>(r),
                                           syn::default_noise().scaled(noise_scale));
    EstimatorConfig cfg;
    cfg.cost.kind = kind;
    cfg.round = round;
    cfg.seed = 7 + static_cast<std::uint64_t>(r);
    const Estimate e = identify(traj.noisy, cfg);
    if (!e.ok()) {
      ++cell.failed;
      continue;
    }
    cell.err.push_back(100.0 * syn::max_relative_error(e.c, e.L, truth));
    cell.seconds.push_back(e.seconds);
    cell.converged += e.converged ? 1 : 0;
  }
  return cell;
}

void probe() {
  const syn::Preset p = syn::nitinol_presets()[1];
  const rod::WireParams truth = syn::params_of(p);
  const auto traj = syn::make_trajectory(truth, 10, 1, syn::Noise{});
  CostOptions opt;
  opt.length_scale_m = 0.55;
  for (int steps : {0, 50, 100, 200, 400}) {
    opt.integrator_steps = steps;
    Eigen::VectorXd r;
    double t0 = now();
    int reps = 20;
    for (int i = 0; i < reps; ++i) absolute_residuals(truth, traj.clean, opt, r);
    const double ta = (now() - t0) / reps / 10;
    const double ra = r.norm();
    t0 = now();
    for (int i = 0; i < reps; ++i) differential_residuals(truth, traj.clean, opt, r);
    const double td = (now() - t0) / reps / 9;
    std::printf("steps %4d: absolute |r| %.3e (%.1f us/sample)  differential |r| %.3e (%.1f us/pair)\n",
                steps, ra, ta * 1e6, r.norm(), td * 1e6);
  }
  // Finite-step model error of the differential cost against the step size.
  opt.integrator_steps = 400;
  for (double step : {0.8, 0.4, 0.2, 0.1}) {
    const auto t = syn::make_trajectory(truth, 6, 3, syn::Noise{}, step);
    Eigen::VectorXd r;
    opt.jacobian_point = JacobianPoint::kMidpoint;
    differential_residuals(truth, t.clean, opt, r);
    const double mid = r.norm();
    opt.jacobian_point = JacobianPoint::kStart;
    differential_residuals(truth, t.clean, opt, r);
    std::printf("step %.2f: differential |r| midpoint %.3e start %.3e\n", step, mid, r.norm());
  }
}

void compare(int repeats) {
  const syn::Preset p = syn::nitinol_presets()[1];
  std::printf("### Cost comparison, %s, general wire (4 parameters), %d trajectories per cell\n\n", p.name,
              repeats);
  std::printf(
      "| cost | noise | n=3 | n=5 | n=10 | n=20 | time/identify n=10 |\n|---|---|---|---|---|---|---|\n");
  for (CostKind kind : {CostKind::kDifferential, CostKind::kAbsolute}) {
    for (double noise : {0.0, 0.5, 1.0, 2.0}) {
      std::printf("| %s | %.1f× |", kind == CostKind::kDifferential ? "differential" : "absolute", noise);
      double t10 = 0.0;
      for (int n : {3, 5, 10, 20}) {
        const Cell c = run_cell(p, kind, n, noise, repeats, false);
        std::printf(" %.2f / %.2f%s |", median(c.err), maxv(c.err), c.failed ? " (fail)" : "");
        if (n == 10) t10 = median(c.seconds);
        std::fflush(stdout);
      }
      std::printf(" %.2f s |\n", t10);
    }
  }
  std::printf(
      "\ncells: median / max over trajectories of the largest relative error over (c1,c2,c3,L), %%\n");
}

void table(int repeats, CostKind kind) {
  std::printf("### Error against number of samples, %s cost, %d trajectories per cell, 1× default noise\n\n",
              kind == CostKind::kDifferential ? "differential" : "absolute", repeats);
  std::printf(
      "| preset | wire model | n=2 | n=3 | n=5 | n=10 | n=20 | converged at n=10 "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& p : syn::nitinol_presets()) {
    for (bool round : {false, true}) {
      std::printf("| %s | %s |", p.name, round ? "round (c2=c3)" : "general");
      int conv10 = 0;
      for (int n : {2, 3, 5, 10, 20}) {
        const Cell c = run_cell(p, kind, n, 1.0, repeats, round);
        if (c.err.empty()) {
          std::printf(" — |");
        } else {
          std::printf(" %.2f / %.2f |", median(c.err), maxv(c.err));
        }
        if (n == 10) conv10 = c.converged;
        std::fflush(stdout);
      }
      std::printf(" %d/%d |\n", conv10, repeats);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Samples from the simulator: sim::World (gravity, the sensor model of common/sim with its
// default noise, drift and spikes; calibrated: no cross-talk, no quadratic term, as `ftwire demo`
// configures it) through the sensing pipeline configured as the demo's ftwire-sensing, sampled at
// rest like ftwire-identify (settle 0.3 s, average the valid wire states of 0.2 s), along an
// excitation planned like `ftwire identify --excite` in the demo (nominal stiffness 10 % and
// length 5 % off, 0.1 m / 0.6 rad workspace).

struct SimRun {
  sim::Wire truth;
  std::vector<Sample> samples;
  std::vector<Vec6> true_a;  ///< true wrench at each sample (diagnostics only)
  std::string error;
};

const char* kDemoSensing =
    "frame: {preset: reference_hardware}\n"
    "gravity: {enabled: true, mass_kg: 0.35, cog_m: [0, 0, 0.06]}\n"
    "tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}\n"
    "filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}\n";

class SimChain {
 public:
  SimChain(const std::string& preset, std::uint64_t seed, bool ideal_sensor) {
    sim::WorldConfig wc = sim::WorldConfig::from_preset(preset);
    wc.seed = seed;
    if (ideal_sensor) {
      wc.sensor = sim::FtSensorConfig::ideal();
    } else {
      wc.sensor.cross_talk = Mat6::Identity();
      wc.sensor.quadratic = Vec6::Zero();
    }
    wc.arm.max_linear_speed = 0.15;
    wc.arm.max_angular_speed = 1.0;
    // FTWIRE_STUDY_ARM_NOISE=per_command|pose_field keeps the simulator's arm noise (ArmState.b is
    // the pose actually reached, so identification should not care); unset: a noise-free arm.
    const char* arm_noise = std::getenv("FTWIRE_STUDY_ARM_NOISE");
    if (arm_noise == nullptr) {
      wc.arm.position_noise_std = 0.0;
      wc.arm.rotation_noise_std = 0.0;
    } else if (std::string(arm_noise) == "pose_field") {
      wc.arm.noise_model = sim::ArmNoiseModel::kPoseField;
    }
    world_ = std::make_unique<sim::World>(wc);
    sensing::PipelineConfig pc;
    if (!ideal_sensor) {
      if (auto e = sensing::parse_pipeline_config_string(kDemoSensing, pc)) throw std::runtime_error(*e);
    }
    pipeline_ = std::make_unique<sensing::Pipeline>(pc);
    pipeline_->set_base_orientation(wc.base_in_world.linear());
    ideal_ = ideal_sensor;
  }
  sim::World& world() { return *world_; }

  /// Advances `seconds`; returns the valid wire states produced.
  std::vector<Vec6> advance(double seconds) {
    std::vector<Vec6> out;
    const int n = static_cast<int>(std::lround(seconds / 0.01));
    for (int k = 0; k < n; ++k) {
      world_->step(0.01);
      for (const auto& w : world_->take_wrench_samples()) {
        sensing::WrenchSample s;
        s.stamp_ns = w.stamp_ns;
        s.sequence = ++sequence_;
        s.wrench = w.wrench;
        const auto p = pipeline_->process(s);
        if (p.flags == 0 && p.wrench.allFinite()) out.push_back(p.wrench);
      }
      world_->take_marker_frames();
      world_->take_events();
    }
    return out;
  }
  /// One sample at rest: settle, then the mean of the valid states of the window.
  std::optional<Sample> sample_at_rest() {
    advance(0.3);
    const auto w = advance(0.2);
    if (w.size() < 3) return std::nullopt;
    Sample s;
    s.t = static_cast<double>(world_->time_ns()) * 1e-9;
    for (const auto& a : w) s.a += a;
    s.a /= static_cast<double>(w.size());
    last_truth_ = world_->ground_truth().a;
    if (ideal_) s.a = last_truth_;
    s.b = world_->arm_state().b;
    s.gravity_base = world_->gravity_base();
    return s;
  }
  bool go(const Pose& b) {
    if (!world_->command(b).accepted) return false;
    for (int k = 0; k < 2000; ++k) {
      advance(0.01);
      if (!world_->arm_state().moving) return true;
    }
    return false;
  }

 private:
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<sensing::Pipeline> pipeline_;
  std::uint64_t sequence_ = 0;
  bool ideal_ = false;

 public:
  Vec6 last_truth_ = Vec6::Zero();  ///< true wrench at the last sample (diagnostics only)
};

SimRun simulate(const std::string& preset, std::uint64_t seed, int n_samples, bool ideal_sensor) {
  SimRun run;
  try {
    SimChain chain(preset, seed, ideal_sensor);
    run.truth = chain.world().config().wire;
    chain.advance(1.0);  // filter and sensor settle
    auto s0 = chain.sample_at_rest();
    if (!s0) throw std::runtime_error("no start sample");
    run.samples.push_back(*s0);
    run.true_a.push_back(chain.last_truth_);
    rod::WireParams nominal;
    nominal.c = Vec3::Constant(run.truth.c.y() * 1.1);
    nominal.L = run.truth.L * 1.05;
    ExcitationOptions eo;
    eo.poses = n_samples - 1;
    eo.max_translation_m = 0.1;
    eo.max_rotation_rad = 0.6;
    eo.seed = seed;
    const ExcitationPlan plan = plan_excitation(nominal, s0->a, s0->b, eo);
    if (!plan.ok) throw std::runtime_error("plan: " + plan.error);
    for (const auto& p : plan.poses) {
      if (!chain.go(p.b)) throw std::runtime_error("arm did not reach a pose");
      auto s = chain.sample_at_rest();
      if (!s) throw std::runtime_error("no sample");
      run.samples.push_back(*s);
      run.true_a.push_back(chain.last_truth_);
    }
  } catch (const std::exception& e) {
    run.error = e.what();
  }
  return run;
}

double max_rel_error(const Estimate& e, const sim::Wire& w) {
  double m = std::abs(e.L / w.L - 1.0);
  for (int i = 0; i < 3; ++i) m = std::max(m, std::abs(e.c[i] / w.c[i] - 1.0));
  return m;
}

EstimatorConfig sim_config(CostKind kind, bool gravity, const sim::Wire& truth, std::uint64_t seed,
                           WrenchOffset offset = WrenchOffset::kNone) {
  EstimatorConfig cfg;
  cfg.cost.wrench_offset = offset;
  cfg.cost.kind = kind;
  cfg.seed = seed;
  cfg.cost.gravity.enabled = gravity;
  cfg.cost.gravity.line_density_kg_m = truth.rho_a;
  return cfg;
}

/// Measurement error of the sampled wire state against the truth, per sample.
void sim_noise(const std::string& preset, std::uint64_t seed) {
  const SimRun r = simulate(preset, seed, 20, false);
  if (!r.error.empty()) std::printf("error: %s\n", r.error.c_str());
  const double ts = r.truth.c.y() / r.truth.L, fs = r.truth.c.y() / (r.truth.L * r.truth.L);
  std::printf("torque scale c2/L %.4f N·m, force scale c2/L² %.4f N\n", ts, fs);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    const Vec6 d = r.samples[i].a - r.true_a[i];
    std::printf("t %6.2f  dtau %+.5f %+.5f %+.5f  df %+.4f %+.4f %+.4f   |a| %.3f %.3f\n", r.samples[i].t,
                d[0], d[1], d[2], d[3], d[4], d[5], r.true_a[i].head<3>().norm(),
                r.true_a[i].tail<3>().norm());
  }
}

/// One estimator variant of the simulator table.
struct Variant {
  const char* cost;
  const char* model;
  CostKind kind;
  bool gravity;
  WrenchOffset offset;
  bool whiten = false;
};

/// Variants by name list ("all" or a comma-separated subset of a, a-g, a-go, a-gl, d, d-g).
std::vector<Variant> variants(const std::string& which) {
  const std::vector<std::pair<std::string, Variant>> all = {
      {"a", {"absolute", "gravity-free", CostKind::kAbsolute, false, WrenchOffset::kNone}},
      {"a-g", {"absolute", "loaded", CostKind::kAbsolute, true, WrenchOffset::kNone}},
      {"a-go", {"absolute", "loaded + constant offset", CostKind::kAbsolute, true, WrenchOffset::kConstant}},
      {"a-gl", {"absolute", "loaded + linear drift", CostKind::kAbsolute, true, WrenchOffset::kLinear}},
      {"a-gw",
       {"absolute", "loaded + noise weighting", CostKind::kAbsolute, true, WrenchOffset::kNone, true}},
      {"a-gwo",
       {"absolute", "loaded + noise weighting + offset", CostKind::kAbsolute, true, WrenchOffset::kConstant,
        true}},
      {"d", {"differential", "gravity-free", CostKind::kDifferential, false, WrenchOffset::kNone}},
      {"d-g", {"differential", "loaded", CostKind::kDifferential, true, WrenchOffset::kNone}},
  };
  std::vector<Variant> out;
  for (const auto& [name, v] : all) {
    if (which == "all" || ("," + which + ",").find("," + name + ",") != std::string::npos) out.push_back(v);
  }
  return out;
}

/// Error against number of samples, simulator samples, for the four Nitinol presets.
void sim_table(int seeds, bool ideal_sensor, const std::vector<int>& counts, const std::string& which,
               const std::string& preset_filter) {
  std::vector<std::string> presets = {"nitinol-2mm-630", "nitinol-2mm-820", "nitinol-3mm-820",
                                      "nitinol-3mm-910"};
  if (!preset_filter.empty()) presets = {preset_filter};
  const int n_max = *std::max_element(counts.begin(), counts.end());
  std::printf(
      "### Simulator samples (%s), seeds 1..%d: median / max over seeds of the largest relative error over "
      "(c1, c2, c3, L), %%\n\n",
      ideal_sensor ? "ideal sensor, true wrench" : "gravity on, default sensor noise, calibrated", seeds);
  std::printf("| preset | cost | model |");
  for (int n : counts) std::printf(" n=%d |", n);
  std::printf(" conv. n=10 | s/identify n=10 |\n|---|---|---|");
  for (std::size_t i = 0; i < counts.size() + 2; ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& preset : presets) {
    std::vector<SimRun> runs;
    for (int s = 1; s <= seeds; ++s) {
      runs.push_back(simulate(preset, static_cast<std::uint64_t>(s), n_max, ideal_sensor));
      if (!runs.back().error.empty())
        std::printf("<!-- %s seed %d: %s -->\n", preset.c_str(), s, runs.back().error.c_str());
    }
    for (const Variant& v : variants(which)) {
      std::printf("| %s | %s | %s |", preset.c_str(), v.cost, v.model);
      int conv10 = 0;
      double t10 = 0.0;
      for (int n : counts) {
        std::vector<double> err;
        std::vector<double> secs;
        for (std::size_t s = 0; s < runs.size(); ++s) {
          const SimRun& r = runs[s];
          if (static_cast<int>(r.samples.size()) < n) continue;
          const std::vector<Sample> first(r.samples.begin(), r.samples.begin() + n);
          EstimatorConfig cfg = sim_config(v.kind, v.gravity, r.truth, 7 + s, v.offset);
          cfg.cost.noise.enabled = v.whiten;
          const Estimate e = identify(first, cfg);
          if (!e.ok()) {
            err.push_back(1e9);
            continue;
          }
          err.push_back(100.0 * max_rel_error(e, r.truth));
          secs.push_back(e.seconds);
          if (std::getenv("FTWIRE_STUDY_VERBOSE") != nullptr)
            std::fprintf(stderr,
                         "%s %s seed %zu n %d: c %.4f %.4f %.4f L %.4f err %.2f%% converged %d cost %.3g\n",
                         preset.c_str(), v.model, s + 1, n, e.c[0], e.c[1], e.c[2], e.L, err.back(),
                         e.converged ? 1 : 0, e.cost);
          if (n == 10) conv10 += e.converged ? 1 : 0;
        }
        if (err.empty()) {
          std::printf(" — |");
        } else if (maxv(err) >= 1e8) {
          std::printf(" %.2f / fail |", median(err));
        } else {
          std::printf(" %.2f / %.2f |", median(err), maxv(err));
        }
        if (n == 10) t10 = median(secs);
        std::fflush(stdout);
      }
      std::printf(" %d/%d | %.2f |\n", conv10, seeds, t10);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "probe";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  if (mode == "probe") probe();
  if (mode == "compare") compare(repeats);
  if (mode == "table") table(repeats, CostKind::kAbsolute);
  if (mode == "table-differential") table(repeats, CostKind::kDifferential);
  if (mode == "sim-noise")
    sim_noise(argc > 3 ? argv[3] : "nitinol-2mm-820", static_cast<std::uint64_t>(repeats));
  const std::string which = argc > 3 ? argv[3] : "all";
  const std::string preset = argc > 4 ? argv[4] : "";
  if (mode == "sim") sim_table(repeats, false, {3, 5, 10, 20}, which, preset);
  if (mode == "sim-ideal") sim_table(repeats, true, {3, 5, 10}, which, preset);
  return 0;
}
