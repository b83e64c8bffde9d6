/// `ftwire experiment control`: the control experiment of the thesis (Table 4.3) over the real
/// system. N random start/goal pairs whose straight line in A is stable; for each pair the arm is
/// brought to the start (closed loop, loose tolerance) and then drives to the goal in closed loop
/// (GOTO) and, from the start again, in open loop (OPEN_LOOP: the model's poses computed once),
/// with the simulator's arm noise off and on (σ = 10 mm, 3° per world axis; see "Arm noise").
/// The shape error at the goal is the RMS distance (mm) between the simulator's true centreline
/// and the model's shape of the goal wrench (identified parameters, as in `ftwire demo`).
///
///   ftwire experiment control [--pairs N] [--seed S] [--out DIR] [--preset P] [--domain D]
///                             [--noise both|on|off] [--no-gate] [--max-closed-noise-mm X]
///                             [--min-ratio R] [--speed s] [--noise-model pose_field|per_command]
///
/// Writes DIR/results.json (per trial and per condition) and prints a table. Exit 0 when the
/// targets hold — closed loop with noise ≤ --max-closed-noise-mm (6) mean and open/closed ≥
/// --min-ratio (1.8); with --noise off the same bounds apply to the noise-free pair — or with
/// --no-gate when every condition ran; 1 otherwise; 2 on bad input; 130 on Ctrl-C.
///
/// The controller's model is the identified one (ftwire-arm takes the latched WireParams of
/// ftwire-identify, as in the demo); the pairs are drawn with the true parameters so that every
/// condition runs the same pairs.
///
/// Arm noise: `--noise-model pose_field` (the default) draws the simulator's positioning error as
/// a repeatable, smooth field of the commanded pose (σ = 10 mm, 3° per world axis, like a real
/// arm's calibration error): closed-loop feedback can cancel it. `per_command` draws a fresh
/// error for every command, which no feedback can beat (every correction brings a new draw of
/// 20–40 mm of shape on this wire; the error's stationary spread is 1/√(K(2 − K)) ≈ 1.7 draws
/// for K = 0.2).
///
/// Measured (seed 1, 30 pairs, Nitinol 3 mm 820, gravity on, pose_field; 822 s): closed loop
/// 3.39 ± 1.17 mm without arm noise and 4.65 ± 2.71 mm (max 10.5) with it; open loop 3.76 ±
/// 1.22 mm and 17.47 ± 7.82 mm (max 36.2); open/closed with noise 3.75×; every trial reached its
/// goal. Without noise both loops end near the identified model's own error (c within 0.5 %).
/// With the gravity-loaded controller model (--arm-model loaded, the default since; 849 s):
/// closed 3.35 ± 1.11 / 4.93 ± 2.66 mm (max 10.7), open 3.81 ± 1.50 / 17.98 ± 7.99 mm (max
/// 34.4), 3.65×: the end point is set by the sensed wrench, not by J, so it hardly changes.
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "ftwire/control/experiment_pairs.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/world.hpp"
#include "system/experiments.hpp"
#include "system/pairs.hpp"
#include "system/shape_error.hpp"
#include "system/stats.hpp"
#include "system/system.hpp"

namespace ftwire::cli {
namespace {
using namespace std::chrono_literals;
using geometry::Pose;
using geometry::Vec6;
using json = nlohmann::json;
namespace C = wire_msgs::msg::TaskRequest_Constants;

struct ControlOptions {
  int pairs = 30;
  std::uint64_t seed = 1;
  std::string out = "out/experiment-control";
  std::string preset = "nitinol-3mm-820";
  int domain = -1;
  std::string noise = "both";  ///< both | on | off
  /// Simulator arm noise model: pose_field (the default: repeatable, smooth in the pose, as a
  /// real arm's calibration error) or per_command (a fresh draw for every command).
  std::string noise_model = "pose_field";
  std::string arm_model = "loaded";  ///< ftwire-arm's controller model: rod (weightless) or loaded
  bool no_gate = false;
  double max_closed_noise_mm = 6.0;  ///< target: closed loop with noise, mean shape error
  double min_ratio = 1.8;            ///< target: open / closed with noise, mean shape error
  double speed = 1.0;                ///< simulator speed (realtime)
  double gain = 0.2;                 ///< K
  double tolerance = 0.05;           ///< ε (normalised A metric)
  int samples = 10;                  ///< wrench samples averaged per step
  int refine_samples = 60;           ///< samples near the goal (ftwire-arm refine_samples; 0 = off)
  int max_steps = 100;               ///< closed-loop step budget of a trial
  bool no_fusion = false;            ///< feedback from the wrench alone (no pose fusion)
};

using Pair = control::ExperimentPair;

struct Trial {
  int pair = 0;
  bool noise = false;
  bool closed = false;
  bool start_reached = false;
  double start_error = 0.0;
  system::TaskResult result;
  double shape_error_mm = std::nan("");
  double estimate_error_mm = std::nan("");
};

json trial_json(const Trial& t) {
  const auto num = system::finite_or_null;
  return {{"pair", t.pair},
          {"noise", t.noise},
          {"mode", t.closed ? "closed" : "open"},
          {"start_reached", t.start_reached},
          {"start_error", num(t.start_error)},
          {"reached", t.result.reached},
          {"steps", t.result.steps},
          {"final_error", num(t.result.error)},
          {"reason", t.result.reason},
          {"seconds", t.result.seconds},
          {"shape_error_mm", num(t.shape_error_mm)},
          {"estimate_error_mm", num(t.estimate_error_mm)}};
}

class ControlExperiment {
 public:
  explicit ControlExperiment(ControlOptions o) : opt_(std::move(o)) {}
  int run();

 private:
  /// One system with the arm noise off or on: identify, then every pair closed and open loop.
  void run_condition(bool noise, const std::vector<Pair>& pairs);

  ControlOptions opt_;
  std::vector<Trial> trials_;
  json systems_ = json::array();
  std::vector<std::string> failures_;
};

void ControlExperiment::run_condition(bool noise, const std::vector<Pair>& pairs) {
  const std::string tag = noise ? "noise-on" : "noise-off";
  system::System sys(opt_.out + "/" + tag, "ftwire-experiment", opt_.seed);
  json info = {{"noise", noise}, {"dir", sys.dir()}};
  try {
    sys.open_domain(opt_.domain);
    system::SystemConfig cfg;
    cfg.preset = opt_.preset;
    cfg.seed = opt_.seed * 2 + (noise ? 1 : 0);
    cfg.sim_speed = opt_.speed;
    cfg.arm_position_noise = noise ? 0.010 : 0.0;
    cfg.arm_rotation_noise_deg = noise ? 3.0 : 0.0;
    cfg.arm_noise_model = opt_.noise_model;
    cfg.arm_loaded_model = opt_.arm_model == "loaded";
    cfg.shape_collision_detector = false;
    char arm[256];
    std::snprintf(arm, sizeof arm,
                  "{samples: %d, refine_samples: %d, tolerance: %g, gain: %g, max_steps: %d}", opt_.samples,
                  opt_.refine_samples > opt_.samples ? opt_.refine_samples : 0, opt_.tolerance, opt_.gain,
                  opt_.max_steps);
    cfg.fusion = !opt_.no_fusion;
    cfg.arm_section = arm;
    const auto& w = sys.write_config(cfg);
    sys.connect();
    sys.start_children();
    sys.wait_healthy(false);
    // As the demo: identify first (nominal parameters 10 % / 5 % off), the controller's model is
    // the identified one (ftwire-arm takes the latched WireParams).
    system::IdentifyOptions io;
    io.nominal_c = w.c.y() * 1.1;
    io.nominal_length = w.L * 1.05;
    const auto id = sys.identify(io);
    info["identified"] = {{"c", id.c}, {"L", id.params.L}, {"converged", id.converged}};
    info["domain"] = sys.domain();
    sys.wait_for_arm();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      for (const bool closed : {true, false}) {
        Trial t;
        t.pair = static_cast<int>(i);
        t.noise = noise;
        t.closed = closed;
        // To the start in closed loop; loose, as both modes start from where the arm is.
        wire_msgs::msg::TaskRequest go;
        go.kind(C::GOTO);
        go.goal_wrench(dds::to_array(pairs[i].start));
        go.tolerance(std::max(0.15, opt_.tolerance));
        go.max_steps(40);
        const auto s = sys.run_task(go, 60.0);
        t.start_reached = s.reached;
        t.start_error = s.error;
        wire_msgs::msg::TaskRequest req;
        req.kind(closed ? C::GOTO : C::OPEN_LOOP);
        req.goal_wrench(dds::to_array(pairs[i].goal));
        t.result = sys.run_task(req, 180.0);
        sys.sleep_checked(600ms);  // fresh truth after the last step
        if (const auto tr = sys.truth()) {
          const auto truth = system::to_points(tr->points());
          t.shape_error_mm = system::rms_mm(
              truth, system::loaded_model_shape(
                         id.params, w.rho_a,
                         rod::gravity_in_base(sim::WorldConfig::default_base(),
                                              geometry::Vec3(0.0, 0.0, -sim::kStandardGravity)),
                         pairs[i].goal, static_cast<int>(truth.size())));
          if (const auto sh = sys.shape())
            t.estimate_error_mm = system::rms_mm(truth, system::to_points(sh->points()));
        }
        char line[256];
        std::snprintf(line, sizeof line,
                      "%s pair %2zu %-6s: %s in %3d steps, error %.3f, shape error %.2f mm%s%s", tag.c_str(),
                      i + 1, closed ? "closed" : "open", t.result.reached ? "reached" : "ended",
                      t.result.steps, t.result.error, t.shape_error_mm, t.result.reason.empty() ? "" : ", ",
                      t.result.reason.c_str());
        sys.say(line);
        trials_.push_back(t);
      }
    }
  } catch (const std::exception& e) {
    failures_.push_back(tag + ": " + e.what());
    sys.say(std::string("stopping: ") + e.what());
  }
  const std::string stopped = sys.shutdown();
  if (!stopped.empty()) failures_.push_back(tag + ": " + stopped);
  info["seconds"] = sys.elapsed();
  systems_.push_back(info);
}

int ControlExperiment::run() {
  system::install_interrupt_handler();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Pair> pairs;
  sim::Wire w;
  try {
    w = sim::preset(opt_.preset);
    pairs = system::make_pairs(w, opt_.pairs, opt_.seed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftwire experiment control: %s\n", e.what());
    return 2;
  }
  std::printf(
      "%d start/goal pairs (mean distance %.2f, normalised A metric), preset %s\n", opt_.pairs,
      [&] {
        double s = 0;
        for (const auto& p : pairs) s += p.distance;
        return s / static_cast<double>(pairs.size());
      }(),
      opt_.preset.c_str());
  std::vector<bool> noises;
  if (opt_.noise != "on") noises.push_back(false);
  if (opt_.noise != "off") noises.push_back(true);
  for (const bool noise : noises) {
    if (system::interrupted()) break;
    run_condition(noise, pairs);
  }

  // Per condition.
  json conditions = json::array();
  std::map<std::string, system::Summary> by_name;
  std::printf("\n%-22s %4s %8s %18s %10s %8s\n", "condition", "n", "reached", "shape error (mm)", "max (mm)",
              "steps");
  for (const bool noise : noises) {
    for (const bool closed : {true, false}) {
      std::vector<double> err;
      int reached = 0, n = 0;
      double steps = 0;
      json list = json::array();
      for (const auto& t : trials_) {
        if (t.noise != noise || t.closed != closed) continue;
        ++n;
        reached += t.result.reached ? 1 : 0;
        steps += t.result.steps;
        err.push_back(t.shape_error_mm);
        list.push_back(trial_json(t));
      }
      const auto s = system::summarize(err);
      const std::string name = std::string(closed ? "closed" : "open") + (noise ? "_noise" : "_no_noise");
      by_name[name] = s;
      conditions.push_back({{"name", name},
                            {"noise", noise},
                            {"mode", closed ? "closed" : "open"},
                            {"trials", n},
                            {"reached", reached},
                            {"shape_error_mm", system::to_json(s)},
                            {"mean_steps", n > 0 ? steps / n : 0.0},
                            {"per_trial", list}});
      std::printf("%-22s %4d %8d %10.2f ± %5.2f %10.2f %8.1f\n", name.c_str(), n, reached, s.mean, s.std,
                  s.max, n > 0 ? steps / n : 0.0);
    }
  }
  // Gate.
  std::string why;
  if (!failures_.empty()) why = failures_.front();
  // The targets apply to the conditions with arm noise; without them (--noise off) to those
  // without noise.
  const std::string suffix = by_name.count("closed_noise") > 0 ? "_noise" : "_no_noise";
  double ratio = std::nan("");
  if (by_name.count("closed" + suffix) > 0 && by_name.count("open" + suffix) > 0) {
    const auto& c = by_name["closed" + suffix];
    const auto& o = by_name["open" + suffix];
    ratio = o.mean / c.mean;
    if (why.empty() && c.n < static_cast<int>(pairs.size())) why = "closed" + suffix + ": missing trials";
    if (why.empty() && !(c.mean <= opt_.max_closed_noise_mm))
      why = "closed" + suffix + ": mean shape error above the target";
    if (why.empty() && !(ratio >= opt_.min_ratio))
      why = "open/closed ratio (" + suffix.substr(1) + ") below the target";
  }
  const bool passed = opt_.no_gate ? failures_.empty() : why.empty();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json pj = json::array();
  for (const auto& p : pairs)
    pj.push_back(
        {{"start", dds::to_array(p.start)}, {"goal", dds::to_array(p.goal)}, {"distance", p.distance}});
  json out = {{"experiment", "control"},
              {"preset", opt_.preset},
              {"seed", opt_.seed},
              {"pairs", pj},
              {"controller",
               {{"gain", opt_.gain},
                {"tolerance", opt_.tolerance},
                {"samples", opt_.samples},
                {"refine_samples", opt_.refine_samples},
                {"fusion", !opt_.no_fusion},
                {"max_steps", opt_.max_steps}}},
              {"arm_noise", {{"position_m", 0.010}, {"rotation_deg", 3.0}, {"model", opt_.noise_model}}},
              {"arm_model", opt_.arm_model},
              {"systems", systems_},
              {"conditions", conditions},
              {"targets", {{"max_closed_noise_mm", opt_.max_closed_noise_mm}, {"min_ratio", opt_.min_ratio}}},
              {"gated_conditions", suffix.substr(1)},
              {"ratio_open_over_closed", system::finite_or_null(ratio)},
              {"failures", failures_},
              {"passed", passed},
              {"failure", why},
              {"seconds", seconds}};
  const std::string path = opt_.out + "/results.json";
  std::ofstream f(path);
  f << out.dump(1) << '\n';
  if (!f) std::fprintf(stderr, "ftwire experiment control: cannot write %s\n", path.c_str());
  if (std::isfinite(ratio)) std::printf("\nopen / closed (%s): %.2f×\n", suffix.substr(1).c_str(), ratio);
  std::printf("%s in %.0f s%s%s — %s\n", why.empty() ? "TARGETS MET" : "TARGETS NOT MET", seconds,
              why.empty() ? "" : ": ", why.c_str(), path.c_str());
  if (system::interrupted()) return 130;
  return passed ? 0 : 1;
}

}  // namespace

FTWIRE_EXPERIMENT("control", [](CLI::App& app) -> std::function<int()> {
  app.description("Control experiment (thesis Table 4.3): open vs closed loop, arm noise off/on");
  auto o = std::make_shared<ControlOptions>();
  app.add_option("--pairs", o->pairs, "random start/goal pairs")->check(CLI::Range(1, 1000));
  app.add_option("--seed", o->seed, "seed of the pairs and the worlds");
  app.add_option("--out", o->out, "output folder (results.json, per-system logs)");
  app.add_option("--preset", o->preset, "wire preset of the simulated world");
  app.add_option("--domain", o->domain, "DDS domain id (default: the first free one from 180 + seed % 50)")
      ->check(CLI::Range(0, 232));
  app.add_option("--noise", o->noise, "arm noise conditions")->check(CLI::IsMember({"both", "on", "off"}));
  app.add_option("--noise-model", o->noise_model, "simulator arm noise model")
      ->check(CLI::IsMember({"pose_field", "per_command"}));
  app.add_option("--arm-model", o->arm_model, "ftwire-arm's wire model (J, open loop, stability)")
      ->check(CLI::IsMember({"loaded", "rod"}));
  app.add_flag("--no-gate", o->no_gate, "exit 0 whenever every condition ran (targets not checked)");
  app.add_option("--max-closed-noise-mm", o->max_closed_noise_mm,
                 "target: closed loop with noise, mean (mm)");
  app.add_option("--min-ratio", o->min_ratio, "target: open / closed loop mean shape error with noise");
  app.add_option("--speed", o->speed, "simulator speed (simulated s per wall s)")
      ->check(CLI::Range(0.1, 10.0));
  app.add_option("--gain", o->gain, "controller gain K")->check(CLI::Range(0.01, 1.99));
  app.add_option("--tolerance", o->tolerance, "stop rule ε, normalised A metric")
      ->check(CLI::Range(1e-4, 1.0));
  app.add_option("--samples", o->samples, "wrench samples averaged per step")->check(CLI::Range(1, 1000));
  app.add_option("--max-steps", o->max_steps, "closed-loop step budget per trial")
      ->check(CLI::Range(1, 10000));
  app.add_option("--refine-samples", o->refine_samples, "samples averaged near the goal (0 = off)")
      ->check(CLI::Range(0, 10000));
  app.add_flag("--no-fusion", o->no_fusion, "feedback from the wrench alone (no pose fusion)");
  return [o] { return ControlExperiment(*o).run(); };
});

}  // namespace ftwire::cli
