/// `ftwire experiment plan`: the narrow-passage experiment of the thesis (§4.2.5, Table 4.4)
/// over the real system. Each trial starts a fresh system (ftwire-sim with the scene's obstacles
/// and arm noise σ = 10 mm, 3° per world axis, sensing, shape, arm, plan) with
/// its own seed, plans from the scene's start to its goal with ftwire-plan (RRT*, FCL), and
/// executes the plan with ftwire-arm: path tracking in closed loop (TRACK) or the plan's poses
/// without feedback (OPEN_LOOP). Success = no `collision` Event from the simulator during the
/// execution. Shape error along the path: at every waypoint passed, the RMS distance (mm) between
/// the simulator's true centreline and the model's shape of that waypoint.
///
///   ftwire experiment plan [--trials T] [--seed S] [--out DIR] [--preset P] [--domain D]
///                          [--scene FILE] [--waypoints N] [--no-gate] [--min-success X]
///                          [--margin M] [--planner-model loaded|rod] [--noise-model M] ...
///
/// The wire of the planner and the controller is the preset's (true parameters; no
/// identification near the obstacles); the scene's start and goal are re-posed for it
/// (planning::rescaled_problem) and, with `--planner-model loaded` (the default), become the
/// heavy wire's equilibria at the scene's gripper poses (planning::heavy_problem); ftwire-plan
/// then checks the gravity-loaded shapes. Writes DIR/results.json and prints a table; exit 0
/// when the closed-loop success rate ≥ --min-success (0.95), or with --no-gate when every trial
/// ran; 1 otherwise; 2 on bad input; 130 on Ctrl-C. "completed" counts the trials that were
/// collision-free and also reached the goal.
///
/// Defaults and why: the 3 mm wire (5× the 2 mm wire's force signal for the same sensor: on the
/// 2 mm wire the path shape error was 23 mm mean and 1 of 3 closed-loop trials collision-free,
/// seed 3), a 10 mm margin (the closed loop's
/// path shape error reaches 14 mm), pose_field arm noise, 40 waypoints (with 15, 12 of 14
/// closed-loop trials were collision-free: between far-apart waypoints the first-order steps
/// drift off the planned path).
///
/// Measured (seed 1, 20 + 20 trials, defaults, 2145 s): closed loop 19/20 collision-free, 17
/// reached the goal (the other two ended on the arm's reach limit, `driver: the arm refused`:
/// the planner's workspace is exactly the arm's reach), path shape error 5.07 ± 3.58 mm (max
/// 22.5); open loop 13/20 collision-free, 9 reached, 39.2 ± 20.6 mm (max 106). The one
/// closed-loop contact (trial 8, reproducible with --only-trial 8) touched post_right's exit
/// edge at arc length 0.38 m near the end of the path, where the planned clearance was the
/// 10 mm margin and the sensed shape is off by up to ~14 mm on this wire. With --margin 0.015
/// (closed loop only, 20 trials, 1780 s) trial 8 passes but trial 16 touches post_left: 19/20
/// again, 16 reached, path shape error 4.93 ± 3.39 mm (max 23.7).
/// With the gravity-loaded controller model (--arm-model loaded, the default since; 2100 s):
/// closed loop 19/20 collision-free (trial 8 again), 16 reached (three ended on the reach
/// limit), path shape error 4.86 ± 3.16 mm (max 16.1); open loop 14/20, 13 reached, 13.7 ±
/// 6.1 mm (max 39.5): the open loop's poses now come from the loaded model too.
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "ftwire/collision/checker.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/planning/heavy_problem.hpp"
#include "ftwire/planning/model.hpp"
#include "ftwire/planning/problem.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/world.hpp"
#include "system/experiments.hpp"
#include "system/shape_error.hpp"
#include "system/stats.hpp"
#include "system/system.hpp"

namespace ftwire::cli {
namespace {
using namespace std::chrono_literals;
using geometry::Vec6;
using json = nlohmann::json;
namespace C = wire_msgs::msg::TaskRequest_Constants;

struct PlanExpOptions {
  int trials = 20;     ///< per mode
  int only_trial = 0;  ///< 1-based: run only this trial (same seed as in the full run); 0 = all
  std::uint64_t seed = 1;
  std::string out = "out/experiment-plan";
  /// The 3 mm wire: 5× the force signal of the 2 mm one for the same sensor noise (the 2 mm
  /// wire's sensed shape is off by 10 mm mean, 36 mm max, more than the passage allows).
  std::string preset = "nitinol-3mm-820";
  int domain = -1;
  std::string scene = "deploy/scenes/narrow_passage.yaml";
  /// Waypoints of the plan. 40 (segments of ≈ 0.9 normalised units on this scene): each step
  /// moves along a straight line in A only to first order (ftwire-arm's Jacobian is the
  /// weightless model's), so long segments let the wire drift off the planned path between
  /// waypoints; with 15 (≈ 2.6 units) 3 of the first 8 closed-loop trials touched a post with
  /// every waypoint's shape error ≤ 5.3 mm.
  int waypoints = 40;
  double time_limit = 5.0;  ///< s, planning
  /// m, the planner's collision margin, replacing the scene's 5 mm: the closed loop's path shape
  /// error on the 3 mm wire is ≈ 5 mm mean, up to ~20 mm (15 mm gave no better success rate).
  double margin = 0.010;
  bool no_gate = false;
  double min_success = 0.95;  ///< closed loop
  double speed = 1.0;
  std::string modes = "both";  ///< both | closed | open
  bool noise = true;           ///< arm noise N(0, 10 mm), N(0, 3°)
  /// Simulator arm noise model: pose_field (default; repeatable, smooth in the pose, as a real
  /// arm's calibration error) or per_command (a fresh draw for every command).
  std::string noise_model = "pose_field";
  std::string arm_model = "loaded";  ///< ftwire-arm's controller model: rod (weightless) or loaded
  /// Wire model of ftwire-plan: loaded (gravity-loaded rod; the 2 mm wire sags ≈ 25 mm, more
  /// than the 5 mm margin) or rod (weightless).
  std::string planner_model = "loaded";
  /// Closed loop: advance to the next waypoint within this (normalised A metric). 0.15 is about
  /// the sensed wire state's error on the 3 mm wire; 1.0 let the wire cut the corner into
  /// post_left.
  double waypoint_tolerance = 0.15;
  double tolerance = 0.1;  ///< closed loop: ε at the last waypoint
  int max_steps = 1000;    ///< closed loop: step budget of the whole path (40 waypoints: 480–640 used)
};

struct PlanTrial {
  int index = 0;
  bool closed = true;
  std::uint64_t seed = 0;
  bool planned = false;
  std::string plan_reason;
  double planning_time = 0.0;
  int waypoints = 0;
  system::TaskResult result;
  bool collision = false;
  std::string collision_text;
  std::vector<double> path_errors_mm;  ///< per waypoint passed
  unsigned waypoints_passed = 0;       ///< last TaskStatus waypoint index (where a collision stopped it)
  /// After a collision: where the true wire touched (arc length, m; < 0: a gripper shape), and
  /// the true centreline's point there (base wire frame, m) — diagnostics.
  double contact_arc_m = std::nan("");
  geometry::Vec3 contact_point = geometry::Vec3::Constant(std::nan(""));
  double goal_error_mm = std::nan("");
  std::string failure;  ///< system failure (the trial did not run to its end)
  [[nodiscard]] bool success() const { return failure.empty() && planned && !collision; }
};

class PlanExperiment {
 public:
  explicit PlanExperiment(PlanExpOptions o) : opt_(std::move(o)) {}
  int run();

 private:
  void run_trial(PlanTrial& t);
  /// Fills t.contact_arc_m / contact_point from the simulator's truth (the wire stays where the
  /// contact stopped it): the deepest contact of an FCL check without margin.
  void locate_contact(PlanTrial& t, system::System& sys) const {
    const auto tr = sys.truth();
    if (!tr) return;
    const auto pts = system::to_points(tr->points());
    if (pts.size() < 2) return;
    std::vector<geometry::Vec3> p;
    p.reserve(pts.size());
    for (const auto& q : pts) p.emplace_back(q.x, q.y, q.z);
    collision::CollisionChecker fcl(problem_.scene, {problem_.wire.radius, 0.002});
    const auto r = fcl.check(p, dds::from_msg(tr->b()));
    const collision::Contact* deepest = nullptr;
    for (const auto& c : r.contacts)
      if (deepest == nullptr || c.distance < deepest->distance) deepest = &c;
    if (deepest == nullptr) return;
    const double ds = problem_.wire.L / static_cast<double>(p.size() - 1);
    t.contact_arc_m = deepest->segment >= 0 ? (deepest->segment + 0.5) * ds : -1.0;
    t.contact_point = deepest->point_wire;
  }
  /// The shape the plan promises at wire state a (the planner's model: loaded or weightless).
  [[nodiscard]] std::vector<system::Point3> expected_shape(const Vec6& a, int points) const {
    return opt_.planner_model == "loaded"
               ? system::loaded_model_shape(problem_.wire, rho_a_, g_base_, a, points)
               : system::model_shape(problem_.wire, a, points);
  }

  PlanExpOptions opt_;
  planning::Problem problem_;
  geometry::Pose b_start_ = geometry::Pose::Identity();
  Vec6 start_ = Vec6::Zero();                       ///< planned start wire state (N·m, N, base wire frame)
  Vec6 goal_ = Vec6::Zero();                        ///< planned goal wire state
  double rho_a_ = 0.0;                              ///< the preset's line density, kg/m
  geometry::Vec3 g_base_ = geometry::Vec3::Zero();  ///< gravity in the base wire frame, m/s²
};

std::string vec_yaml(const geometry::Vec3& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.9g, %.9g, %.9g]", v.x(), v.y(), v.z());
  return b;
}

void PlanExperiment::run_trial(PlanTrial& t) {
  char name[64];
  std::snprintf(name, sizeof name, "/trial-%02d-%s", t.index + 1, t.closed ? "closed" : "open");
  system::System sys(opt_.out + name, "ftwire-experiment-plan", t.seed);
  const auto& w = problem_.wire;
  try {
    sys.open_domain(opt_.domain);
    system::SystemConfig cfg;
    cfg.preset = opt_.preset;
    cfg.seed = t.seed;
    cfg.sim_speed = opt_.speed;
    cfg.initial_b = system::pose_yaml(b_start_);
    cfg.arm_position_noise = opt_.noise ? 0.010 : 0.0;
    cfg.arm_rotation_noise_deg = opt_.noise ? 3.0 : 0.0;
    cfg.arm_noise_model = opt_.noise_model;
    cfg.arm_loaded_model = opt_.arm_model == "loaded";
    cfg.shape_collision_detector = false;
    cfg.services = {"ftwire-sim", "ftwire-sensing", "ftwire-shape", "ftwire-arm", "ftwire-plan"};
    const std::string c = vec_yaml(w.c);
    char L[32];
    std::snprintf(L, sizeof L, "%.9g", w.L);
    char arm[160];
    std::snprintf(arm, sizeof arm, "samples: 10, tolerance: %g, waypoint_tolerance: %g, max_steps: %d",
                  opt_.tolerance, opt_.waypoint_tolerance, opt_.max_steps);
    cfg.arm_section = std::string("{") + arm + ", wire_c: " + c + ", wire_length: " + L + "}";
    char plan_cfg[512];
    int n = std::snprintf(
        plan_cfg, sizeof plan_cfg,
        "{wire_c: %s, wire_length: %s, wire_radius: %.9g, seed: %llu, time_limit: %g, margin: %.9g",
        c.c_str(), L, w.radius, static_cast<unsigned long long>(t.seed), opt_.time_limit,
        problem_.config.collision_margin);
    if (opt_.planner_model == "loaded" && n > 0 && n < static_cast<int>(sizeof plan_cfg))
      n += std::snprintf(plan_cfg + n, sizeof plan_cfg - static_cast<std::size_t>(n),
                         ", model: loaded, line_density_kg_m: %.9g, gravity_base: %s", rho_a_,
                         vec_yaml(g_base_).c_str());
    cfg.plan_section = std::string(plan_cfg) + "}";
    sys.write_config(cfg);
    sys.connect();
    sys.publish_scene(problem_.scene);  // latched: the simulator's obstacles, the planner's scene
    sys.start_children();
    sys.wait_healthy(false);
    sys.wait_for_arm();

    wire_msgs::msg::PlanRequest req;
    req.start(dds::to_array(start_));
    req.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
    req.goal_wrench(dds::to_array(goal_));
    req.use_latched_scene(true);
    req.time_limit(opt_.time_limit);
    req.waypoints(static_cast<unsigned>(opt_.waypoints));
    const auto plan = sys.plan(req, opt_.time_limit + 30.0);
    if (!plan || !plan->success()) {
      t.plan_reason = plan ? plan->reason() : "no answer from ftwire-plan";
      sys.say("plan failed: " + t.plan_reason);
    } else {
      t.planned = true;
      t.planning_time = plan->planning_time();
      t.waypoints = static_cast<int>(plan->waypoints().size());
      char line[160];
      std::snprintf(line, sizeof line, "planned %d waypoints in %.2f s", t.waypoints, t.planning_time);
      sys.say(line);
      sys.take_events();  // only the execution's events count
      wire_msgs::msg::TaskRequest task;
      task.kind(t.closed ? C::TRACK : C::OPEN_LOOP);
      task.path(plan->waypoints());
      task.goal_wrench(plan->waypoints().back().a());
      unsigned passed = 0;
      const auto& path = plan->waypoints();
      t.result = sys.run_task(task, 300.0, [&](const wire_msgs::msg::TaskStatus& s) {
        // Waypoint index w: the states before w have been reached (closed loop) or executed
        // (open loop); the wire is now at path[w − 1].
        if (s.waypoint() <= passed || s.waypoint() > path.size()) return;
        passed = s.waypoint();
        if (const auto tr = sys.truth()) {
          const auto truth = system::to_points(tr->points());
          t.path_errors_mm.push_back(system::rms_mm(
              truth, expected_shape(dds::from_array(path[passed - 1].a()), static_cast<int>(truth.size()))));
        }
      });
      t.waypoints_passed = passed;
      sys.sleep_checked(600ms);
      if (const auto tr = sys.truth()) {
        const auto truth = system::to_points(tr->points());
        t.goal_error_mm = system::rms_mm(
            truth, expected_shape(dds::from_array(path.back().a()), static_cast<int>(truth.size())));
        if (t.result.reached) t.path_errors_mm.push_back(t.goal_error_mm);  // the last waypoint
      }
      for (const auto& e : sys.take_events()) {
        if (e.kind() == wire_msgs::msg::Event_Constants::COLLISION && e.source() == "ftwire-sim") {
          if (!t.collision) {
            t.collision_text = e.text();
            locate_contact(t, sys);
          }
          t.collision = true;
        }
      }
    }
  } catch (const std::exception& e) {
    t.failure = e.what();
    sys.say(std::string("stopping: ") + e.what());
  }
  const std::string stopped = sys.shutdown();
  if (t.failure.empty() && !stopped.empty()) t.failure = stopped;
  const auto s = system::summarize(t.path_errors_mm);
  std::printf("trial %2d %-6s: %s, %s in %d steps%s%s, path shape error mean %.2f max %.2f mm\n", t.index + 1,
              t.closed ? "closed" : "open", t.success() ? "SUCCESS" : "FAILURE",
              t.result.reached ? "reached" : "ended", t.result.steps, t.collision ? ", " : "",
              t.collision ? t.collision_text.c_str()
                          : (t.failure.empty() ? t.plan_reason.c_str() : t.failure.c_str()),
              s.mean, s.max);
  std::fflush(stdout);
}

json trial_json(const PlanTrial& t) {
  const auto num = system::finite_or_null;
  json errs = json::array();
  for (double e : t.path_errors_mm) errs.push_back(num(e));
  return {{"trial", t.index + 1},
          {"mode", t.closed ? "closed" : "open"},
          {"seed", t.seed},
          {"success", t.success()},
          {"planned", t.planned},
          {"plan_reason", t.plan_reason},
          {"planning_time", t.planning_time},
          {"waypoints", t.waypoints},
          {"collision", t.collision},
          {"collision_text", t.collision_text},
          {"reached", t.result.reached},
          {"steps", t.result.steps},
          {"final_error", num(t.result.error)},
          {"reason", t.result.reason},
          {"seconds", t.result.seconds},
          {"path_shape_error_mm", errs},
          {"waypoints_passed", t.waypoints_passed},
          {"contact_arc_m", num(t.contact_arc_m)},
          {"contact_point", {num(t.contact_point.x()), num(t.contact_point.y()), num(t.contact_point.z())}},
          {"goal_shape_error_mm", num(t.goal_error_mm)},
          {"failure", t.failure}};
}

int PlanExperiment::run() {
  system::install_interrupt_handler();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    problem_ = planning::load_problem(opt_.scene);
    const auto truth = sim::preset(opt_.preset);
    rho_a_ = truth.rho_a;
    g_base_ = rod::gravity_in_base(sim::WorldConfig::default_base(),
                                   geometry::Vec3(0.0, 0.0, -sim::kStandardGravity));
    if ((truth.c - problem_.wire.c).norm() > 1e-9 * truth.c.norm() ||
        std::abs(truth.L - problem_.wire.L) > 1e-9 || std::abs(truth.radius - problem_.wire.radius) > 1e-12) {
      // The problem is posed for the preset's wire (the same weightless shapes when c1/c2 agree).
      rod::WireParams w = problem_.wire;
      w.c = truth.c;
      w.L = truth.L;
      w.radius = truth.radius;
      problem_ = planning::rescaled_problem(problem_, w);
      std::printf(
          "note: the scene's wire is replaced by the preset %s (start and goal kept in normalised A)\n",
          opt_.preset.c_str());
    }
    if (opt_.margin >= 0.0) problem_.config.collision_margin = opt_.margin;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ftwire experiment plan: %s\n", e.what());
    return 2;
  }
  // The scene's start and goal are weightless wrenches; they fix the gripper poses b_s, b_g. The
  // arm starts at b_s. With the loaded planner model, start and goal become the heavy wire's
  // equilibria at b_s and b_g (gravity homotopy from the weightless solution: the same branch).
  const planning::HeavyProblem heavy =
      planning::heavy_problem(problem_, opt_.planner_model == "loaded" ? rho_a_ : 0.0, g_base_);
  if (!heavy.ok) {
    std::fprintf(stderr, "ftwire experiment plan: %s\n", heavy.error.c_str());
    return 2;
  }
  b_start_ = heavy.b_start;
  start_ = heavy.problem.start;
  goal_ = heavy.problem.goal;
  std::filesystem::create_directories(opt_.out);
  std::vector<PlanTrial> trials;
  for (int k = 0; k < opt_.trials && !system::interrupted(); ++k) {
    if (opt_.only_trial > 0 && k + 1 != opt_.only_trial) continue;
    for (const bool closed : {true, false}) {
      if ((closed && opt_.modes == "open") || (!closed && opt_.modes == "closed")) continue;
      if (system::interrupted()) break;
      PlanTrial t;
      t.index = k;
      t.closed = closed;
      t.seed = opt_.seed * 1000 + static_cast<std::uint64_t>(k) + 1;
      run_trial(t);
      trials.push_back(t);
    }
  }
  json conditions = json::array();
  std::string why;
  std::printf("\n%-8s %6s %9s %9s %9s %22s %14s %14s\n", "mode", "trials", "success", "reached", "completed",
              "path error mean (mm)", "max (mm)", "goal err (mm)");
  for (const bool closed : {true, false}) {
    int n = 0, ok = 0, reached = 0, completed = 0;
    std::vector<double> all, goal;
    json list = json::array();
    for (const auto& t : trials) {
      if (t.closed != closed) continue;
      ++n;
      ok += t.success() ? 1 : 0;
      reached += t.result.reached ? 1 : 0;
      completed += t.success() && t.result.reached ? 1 : 0;
      all.insert(all.end(), t.path_errors_mm.begin(), t.path_errors_mm.end());
      goal.push_back(t.goal_error_mm);
      list.push_back(trial_json(t));
      if (!t.failure.empty() && why.empty()) why = "trial " + std::to_string(t.index + 1) + ": " + t.failure;
    }
    if (n == 0) continue;
    const auto s = system::summarize(all);
    const auto g = system::summarize(goal);
    const double rate = static_cast<double>(ok) / n;
    conditions.push_back({{"mode", closed ? "closed" : "open"},
                          {"trials", n},
                          {"successes", ok},
                          {"success_rate", rate},
                          {"reached", reached},
                          {"completed", completed},  // collision-free and the goal reached
                          {"path_shape_error_mm", system::to_json(s)},
                          {"goal_shape_error_mm", system::to_json(g)},
                          {"per_trial", list}});
    std::printf("%-8s %6d %8.0f%% %9d %9d %15.2f ± %4.2f %14.2f %14.2f\n", closed ? "closed" : "open", n,
                100.0 * rate, reached, completed, s.mean, s.std, s.max, g.mean);
    if (closed && why.empty() && rate < opt_.min_success) why = "closed-loop success rate below the target";
  }
  const bool ran = std::all_of(trials.begin(), trials.end(), [](const auto& t) { return t.failure.empty(); });
  const bool passed = opt_.no_gate ? ran && !trials.empty() : why.empty() && !trials.empty();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json out = {{"experiment", "plan"},
              {"scene", opt_.scene},
              {"preset", opt_.preset},
              {"seed", opt_.seed},
              {"waypoints", opt_.waypoints},
              {"arm_noise",
               {{"position_m", opt_.noise ? 0.010 : 0.0},
                {"rotation_deg", opt_.noise ? 3.0 : 0.0},
                {"model", opt_.noise_model}}},
              {"planner_model", opt_.planner_model},
              {"arm_model", opt_.arm_model},
              {"margin_m", problem_.config.collision_margin},
              {"tolerance", opt_.tolerance},
              {"waypoint_tolerance", opt_.waypoint_tolerance},
              {"conditions", conditions},
              {"targets", {{"min_success_closed", opt_.min_success}}},
              {"passed", passed},
              {"failure", why},
              {"seconds", seconds}};
  const std::string path = opt_.out + "/results.json";
  std::ofstream fo_json(path);
  fo_json << out.dump(1) << '\n';
  if (!fo_json) std::fprintf(stderr, "ftwire experiment plan: cannot write %s\n", path.c_str());
  std::printf("%s in %.0f s%s%s — %s\n", why.empty() ? "TARGETS MET" : "TARGETS NOT MET", seconds,
              why.empty() ? "" : ": ", why.c_str(), path.c_str());
  if (system::interrupted()) return 130;
  return passed ? 0 : 1;
}

}  // namespace

FTWIRE_EXPERIMENT("plan", [](CLI::App& app) -> std::function<int()> {
  app.description("Narrow-passage experiment (thesis Table 4.4): plan, then track with arm noise");
  auto o = std::make_shared<PlanExpOptions>();
  app.add_option("--trials", o->trials, "trials per mode (closed and open loop)")->check(CLI::Range(1, 1000));
  app.add_option("--seed", o->seed, "seed of the worlds and the planner");
  app.add_option("--out", o->out, "output folder (results.json, per-trial logs)");
  app.add_option("--preset", o->preset, "wire preset of the simulated world");
  app.add_option("--domain", o->domain, "DDS domain id (default: the first free one from 180 + seed % 50)")
      ->check(CLI::Range(0, 232));
  app.add_option("--scene", o->scene, "scene file with a problem: section")->check(CLI::ExistingFile);
  app.add_option("--waypoints", o->waypoints, "waypoints of the plan")->check(CLI::Range(2, 1000));
  app.add_option("--time-limit", o->time_limit, "planning time limit, s")->check(CLI::Range(0.1, 600.0));
  app.add_option("--noise-model", o->noise_model, "simulator arm noise model")
      ->check(CLI::IsMember({"pose_field", "per_command"}));
  app.add_option("--arm-model", o->arm_model, "ftwire-arm's wire model (J, open loop, stability)")
      ->check(CLI::IsMember({"loaded", "rod"}));
  app.add_option("--only-trial", o->only_trial, "run only trial K (1-based, its seed as in the full run)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--margin", o->margin, "planner's collision margin, m (replaces the scene's)")
      ->check(CLI::Range(0.0, 0.1));
  app.add_option("--planner-model", o->planner_model, "wire model of ftwire-plan")
      ->check(CLI::IsMember({"loaded", "rod"}));
  app.add_flag("--no-gate", o->no_gate, "exit 0 whenever every trial ran (target not checked)");
  app.add_option("--min-success", o->min_success, "target: closed-loop success rate")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--speed", o->speed, "simulator speed (simulated s per wall s)")
      ->check(CLI::Range(0.1, 10.0));
  app.add_option("--modes", o->modes, "modes to run")->check(CLI::IsMember({"both", "closed", "open"}));
  app.add_option("--arm-noise", o->noise, "arm noise on (true) or off (false)");
  app.add_option("--waypoint-tolerance", o->waypoint_tolerance,
                 "closed loop: waypoint tolerance (normalised)")
      ->check(CLI::Range(1e-3, 100.0));
  app.add_option("--tolerance", o->tolerance, "closed loop: tolerance at the last waypoint (normalised)")
      ->check(CLI::Range(1e-3, 100.0));
  app.add_option("--max-steps", o->max_steps, "closed loop: step budget of the path")
      ->check(CLI::Range(1, 100000));
  return [o] { return PlanExperiment(*o).run(); };
});

}  // namespace ftwire::cli
