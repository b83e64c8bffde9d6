/// `ftwire demo`: the whole system on one machine. Starts ftwire-sim and every service on a
/// private DDS domain as child processes, identifies the wire from a short excitation, reaches a
/// sequence of goal shapes in closed loop, prints a summary table, writes summary.json and
/// report.html, and stops every child cleanly (also on Ctrl-C and when a child dies).
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <random>

#include "command_registry.hpp"
#include "demo/report.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"
#include "ftwire/sim/world.hpp"
#include "system/pki.hpp"
#include "system/shape_error.hpp"
#include "system/system.hpp"

namespace ftwire::cli {
namespace {
using namespace std::chrono_literals;
using geometry::Pose;
using geometry::Vec6;

struct DemoOptions {
  std::string out = "out/demo";
  std::uint64_t seed = 1;
  bool quick = false;
  std::string preset = "nitinol-3mm-820";
  int domain = -1;
  int goals = 0;            ///< 0 = 2 (quick) or 4
  bool raw_sensor = false;  ///< keep the sensor's cross-talk and non-linearity (uncalibrated)
  /// Identification cost: `absolute` with the gravity-aware (loaded) model and noise-weighted
  /// residuals (system::SystemConfig::gravity_models). Measured (identification_study, gravity on,
  /// sensor noise): ≤ 2.4 % on every Nitinol preset after 10 samples; the differential cost of the
  /// gravity-free model reached ≤ 3.3 % on Nitinol 3 mm but 8–16 % on Nitinol 2 mm.
  std::string cost = "absolute";
  /// Excitation: poses (0 = 10 quick, 14 full) within max_translation / max_rotation of the start
  /// pose. 6 poses in 0.06 m / 0.35 rad left c1 (torsion) poorly observed: σ_c1 ≈ 2.4 % and no
  /// convergence; 10 poses in 0.1 m / 0.6 rad converge in about 13 s with all four within 2 %.
  int poses = 0;
  double max_translation = 0.1;   ///< m
  double max_rotation = 0.6;      ///< rad
  bool round = false;             ///< identify with c2 = c3 (the wire's cross-section is round)
  std::vector<double> initial_b;  ///< start pose of the second gripper: x y z (m) roll pitch yaw (rad)
  bool no_fusion = false;         ///< feedback and live shape from the wrench alone
  double pose_std_mm = 1.0;       ///< σ of the measured gripper pose assumed by the fusion, mm
  double pose_std_deg = 0.29;     ///< its rotation σ, degrees (0.005 rad)
  double max_estimate_mm = 0.0;   ///< pass gate on ftwire-shape's live estimate at the goals (0 = none)
  /// DDS Security: every process with its own identity from `pki_dir` (a make-pki.sh folder;
  /// empty: a fresh PKI in a temporary folder, deleted at the end).
  bool secure = false;
  std::string pki_dir;
};

class Demo {
 public:
  explicit Demo(DemoOptions o) : opt_(std::move(o)), sys_(opt_.out, "ftwire-demo", opt_.seed) {}
  int run();

 private:
  void identify();
  void reach_goals();
  std::optional<Vec6> choose_goal(std::mt19937_64& rng, const Vec6& a_now, const Pose& b_now);
  void run_goal(int index, const Vec6& a_goal);

  DemoOptions opt_;
  system::System sys_;
  demo::Record rec_;
  rod::WireParams identified_;
  double rho_a_ = 0.0;  ///< line density of the simulated wire, kg/m (a known material property)
  std::mutex mutex_;
  double last_wrench_t_ = -1.0;
};

void Demo::identify() {
  system::IdentifyOptions io;
  // The excitation's stability check uses nominal parameters 10 % off the truth: the demo does
  // not know the wire.
  io.nominal_c = rec_.c_true[1] * 1.1;
  io.nominal_length = rec_.L_true * 1.05;
  io.poses = opt_.poses > 0 ? opt_.poses : (opt_.quick ? 10 : 14);
  // After the last pose no new sample comes: a longer wait only delays the demo (the latched
  // estimate is used either way).
  io.timeout_s = opt_.quick ? 10 : 20;
  io.max_translation = opt_.max_translation;
  io.max_rotation = opt_.max_rotation;
  const auto r = sys_.identify(io);
  identified_ = r.params;
  rec_.identify_seconds = r.seconds;
  rec_.c_identified = r.c;
  rec_.sigma_c = r.sigma_c;
  rec_.L_identified = r.params.L;
  rec_.sigma_L = r.sigma_length;
  rec_.converged = r.converged;
  rec_.identified = true;
}

std::optional<Vec6> Demo::choose_goal(std::mt19937_64& rng, const Vec6& a_now, const Pose& b_now) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  rod::ForwardOptions fo;
  fo.points = 2;
  for (int attempt = 0; attempt < 40; ++attempt) {
    Vec6 xi;
    xi << 0.25 * u(rng), 0.25 * u(rng), 0.25 * u(rng), 0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng);
    const Pose b_goal = b_now * geometry::exp_se3(xi);
    const auto s = rod::shoot(identified_, b_goal, a_now);
    if (!s.converged || !s.stable) continue;
    if (rod::distance(identified_, s.a, a_now) < 0.3) continue;  // too close to be interesting
    bool line_ok = true;  // the straight line in A must stay stable (the controller follows it)
    for (int k = 1; k < 10 && line_ok; ++k) {
      const auto f = rod::forward(identified_, a_now + (s.a - a_now) * (k / 10.0), fo);
      line_ok = f.ok && f.stable && !f.singular;
    }
    if (line_ok) return s.a;
  }
  return std::nullopt;
}

void Demo::run_goal(int index, const Vec6& a_goal) {
  demo::GoalRecord g;
  g.a_goal = dds::to_array(a_goal);
  wire_msgs::msg::TaskRequest req;
  req.kind(wire_msgs::msg::TaskRequest_Constants::GOTO);
  req.goal_wrench(dds::to_array(a_goal));
  int printed_step = -1;
  const auto r = sys_.run_task(req, opt_.quick ? 60.0 : 120.0, [&](const wire_msgs::msg::TaskStatus& s) {
    {
      std::lock_guard lock(mutex_);
      rec_.errors.push_back({sys_.elapsed(), s.error(), index});
    }
    if (static_cast<int>(s.step()) >= printed_step + 10) {
      printed_step = static_cast<int>(s.step());
      char line[160];
      std::snprintf(line, sizeof line, "goal %d: step %u, error %.3f", index + 1, s.step(), s.error());
      sys_.say(line);
    }
  });
  g.seconds = r.seconds;
  g.reached = r.reached;
  g.steps = r.steps;
  g.final_error = r.error;
  g.reason = r.reason;
  sys_.sleep_checked(600ms);  // fresh truth and shape after the last step
  if (const auto tr = sys_.truth()) g.true_shape = system::to_points(tr->points());
  if (const auto sh = sys_.shape()) g.estimated_shape = system::to_points(sh->points());
  // The goal shape is the identified model's shape at the goal wrench, with the wire's weight
  // (the demo keeps the world's default base pose, so gravity in the base frame is known).
  const int m = static_cast<int>(std::max<std::size_t>(2, g.true_shape.size()));
  const geometry::Vec3 g_base = rod::gravity_in_base(sim::WorldConfig::default_base(),
                                                     geometry::Vec3(0.0, 0.0, -sim::kStandardGravity));
  g.goal_shape = system::loaded_model_shape(identified_, rho_a_, g_base, a_goal, m);
  g.shape_error_mm = system::rms_mm(g.true_shape, g.goal_shape);
  g.estimate_error_mm = system::rms_mm(g.true_shape, g.estimated_shape);
  char line[256];
  std::snprintf(line, sizeof line, "goal %d: %s in %d steps (%.1f s), error %.3f, shape error %.1f mm%s%s",
                index + 1, g.reached ? "reached" : "NOT reached", g.steps, g.seconds, g.final_error,
                g.shape_error_mm, g.reason.empty() ? "" : ", ", g.reason.c_str());
  sys_.say(line);
  rec_.goals.push_back(g);
}

void Demo::reach_goals() {
  sys_.wait_for_arm();
  std::mt19937_64 rng(opt_.seed * 7919 + 17);
  const int n = opt_.goals > 0 ? opt_.goals : (opt_.quick ? 2 : 4);
  for (int i = 0; i < n; ++i) {
    sys_.check();
    const auto a_now = sys_.valid_wire_state();
    const auto b_now = sys_.arm_pose();
    if (!a_now || !b_now) throw system::Abort("no valid wire state or arm state");
    const auto goal = choose_goal(rng, *a_now, *b_now);
    if (!goal) throw system::Abort("no stable goal found near the current configuration");
    run_goal(i, *goal);
  }
}

int Demo::run() {
  system::install_interrupt_handler();
  rec_.seed = opt_.seed;
  rec_.quick = opt_.quick;
  rec_.preset = opt_.preset;
  rec_.domain = opt_.domain >= 0 ? opt_.domain : 180 + static_cast<int>(opt_.seed % 50);
  rec_.shape_threshold_mm = 30.0;
  rec_.estimate_threshold_mm = opt_.max_estimate_mm;
  rec_.param_threshold = 0.10;
  std::string failure;
  std::string temp_pki;  // made here, deleted at the end (it holds private keys)
  try {
    if (opt_.secure) {
      std::string pki = opt_.pki_dir;
      if (pki.empty()) {
        temp_pki = process::temp_dir("pki");
        pki = temp_pki + "/pki";
        system::make_pki(pki);
      }
      sys_.use_security(pki);
      sys_.say("DDS Security on: every process authenticates with its own identity from " +
               sys_.security_dir());
    }
    rec_.secure = opt_.secure;
    sys_.open_domain(opt_.domain);
    rec_.domain = sys_.domain();
    system::SystemConfig cfg;
    cfg.preset = opt_.preset;
    cfg.seed = opt_.seed;
    cfg.initial_b = system::pose_yaml(opt_.initial_b);
    cfg.raw_sensor = opt_.raw_sensor;
    cfg.identify_cost = opt_.cost;
    cfg.identify_round = opt_.round;
    // The stop rule must sit above the noise of the averaged wire state: with the sensor's
    // 0.05 N force noise (≈ 0.12 normalised units per axis for this wire) a 5-sample mean
    // scatters by ~0.05–0.15, so ε = 0.02 was reached only by a lucky dip (a goal ran out of its
    // 200 steps hovering at 0.04–0.16). 10 samples and ε = 0.05 (≈ 5 mm of shape here; the demo
    // passes at 30 mm).
    // Near the goal 60 samples (0.6 s at 100 Hz): on the soft 2 mm wire the pose leaves a few
    // directions of a loose, and only longer averages resolve them (ftwire-arm refine_samples).
    cfg.arm_section = "{samples: 10, refine_samples: 60, tolerance: 0.05}";
    cfg.fusion = !opt_.no_fusion;
    cfg.pose_std_m = opt_.pose_std_mm * 1e-3;
    cfg.pose_std_rad = opt_.pose_std_deg * M_PI / 180.0;
    const auto& w = sys_.write_config(cfg);
    rec_.c_true = {w.c.x(), w.c.y(), w.c.z()};
    rec_.L_true = w.L;
    rho_a_ = w.rho_a;
    sys_.connect([this](const wire_msgs::msg::WireState& s) {
      const double t = sys_.elapsed();
      std::lock_guard lock(mutex_);
      if (t - last_wrench_t_ < 0.05 || !estimation::wire_flags::is_valid(s.flags())) return;
      last_wrench_t_ = t;
      rec_.wrench.push_back({t, s.a()});
    });
    sys_.start_children();
    sys_.wait_healthy(true);
    identify();
    reach_goals();
  } catch (const std::exception& e) {
    failure = e.what();
    sys_.say(std::string("stopping: ") + e.what());
  }
  // Release DDS before judging, so a late callback cannot touch the record.
  const std::string stopped = sys_.shutdown();
  if (failure.empty()) failure = stopped;
  if (!temp_pki.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(temp_pki, ec);
  }
  const std::string dir = sys_.dir();

  // Pass rule: identification within param_threshold on every parameter, every goal reached
  // with a shape error under shape_threshold_mm, and every child stopped cleanly.
  std::string why = failure;
  if (why.empty() && !rec_.identified) why = "not identified";
  if (why.empty()) {
    for (int i = 0; i < 3; ++i) {
      if (std::abs(rec_.c_identified[static_cast<std::size_t>(i)] / rec_.c_true[static_cast<std::size_t>(i)] -
                   1.0) > rec_.param_threshold) {
        why = "c" + std::to_string(i + 1) + " off by more than 10 %";
      }
    }
    if (std::abs(rec_.L_identified / rec_.L_true - 1.0) > rec_.param_threshold)
      why = "L off by more than 10 %";
  }
  for (std::size_t i = 0; i < rec_.goals.size() && why.empty(); ++i) {
    if (!rec_.goals[i].reached)
      why = "goal " + std::to_string(i + 1) + " not reached: " + rec_.goals[i].reason;
    else if (!(rec_.goals[i].shape_error_mm <= rec_.shape_threshold_mm))
      why = "goal " + std::to_string(i + 1) + " shape error above threshold";
    else if (rec_.estimate_threshold_mm > 0.0 &&
             !(rec_.goals[i].estimate_error_mm <= rec_.estimate_threshold_mm))
      why = "goal " + std::to_string(i + 1) + " live estimate error above threshold";
  }
  rec_.failure = why;
  rec_.passed = why.empty();
  rec_.seconds = sys_.elapsed();

  std::printf("\n%-12s %10s %10s %10s %10s\n", "", "c1", "c2", "c3", "L");
  std::printf("%-12s %10.4f %10.4f %10.4f %10.4f\n", "truth", rec_.c_true[0], rec_.c_true[1], rec_.c_true[2],
              rec_.L_true);
  std::printf("%-12s %10.4f %10.4f %10.4f %10.4f\n", "identified", rec_.c_identified[0], rec_.c_identified[1],
              rec_.c_identified[2], rec_.L_identified);
  std::printf("\n%-6s %-8s %6s %10s %16s %18s %8s\n", "goal", "reached", "steps", "error", "shape err (mm)",
              "estimate err (mm)", "time (s)");
  for (std::size_t i = 0; i < rec_.goals.size(); ++i) {
    const auto& g = rec_.goals[i];
    std::printf("%-6zu %-8s %6d %10.4f %16.2f %18.2f %8.1f\n", i + 1, g.reached ? "yes" : "no", g.steps,
                g.final_error, g.shape_error_mm, g.estimate_error_mm, g.seconds);
  }
  std::string error;
  if (!demo::write_outputs(rec_, dir, &error)) std::fprintf(stderr, "ftwire demo: %s\n", error.c_str());
  std::printf("\n%s in %.1f s%s%s%s — %s/summary.json, %s/report.html\n", rec_.passed ? "PASSED" : "FAILED",
              rec_.seconds, rec_.secure ? " (DDS Security on)" : "", rec_.passed ? "" : ": ",
              rec_.failure.c_str(), dir.c_str(), dir.c_str());
  if (system::interrupted()) return 130;
  return rec_.passed ? 0 : 1;
}

FTWIRE_COMMAND("demo", [](CLI::App& app) -> std::function<int()> {
  app.description("Run the whole system in simulation: identify the wire, reach goal shapes, write a report");
  auto o = std::make_shared<DemoOptions>();
  app.add_option("--out", o->out, "output folder (summary.json, report.html, logs/)");
  app.add_option("--seed", o->seed, "seed of the world, the excitation and the goals");
  app.add_flag("--quick", o->quick, "reduced form (2 goals, short excitation), under two minutes");
  app.add_option("--preset", o->preset, "wire preset of the simulated world");
  app.add_option("--domain", o->domain, "DDS domain id (default: the first free one from 180 + seed % 50)")
      ->check(CLI::Range(0, 232));
  app.add_flag("--raw-sensor", o->raw_sensor, "uncalibrated sensor (cross-talk and non-linearity left in)");
  app.add_option("--cost", o->cost, "identification cost")
      ->check(CLI::IsMember({"absolute", "differential"}));
  app.add_option("--poses", o->poses, "excitation poses (default 10 quick, 14 full)")
      ->check(CLI::Range(1, 100));
  app.add_option("--max-translation", o->max_translation, "excitation workspace, m")
      ->check(CLI::Range(0.005, 0.3));
  app.add_option("--max-rotation", o->max_rotation, "excitation workspace, rad")
      ->check(CLI::Range(0.02, 1.5));
  app.add_flag("--round", o->round, "identify a round wire (c2 = c3)");
  app.add_option("--initial-b", o->initial_b, "start pose of the second gripper: x y z roll pitch yaw")
      ->expected(6);
  app.add_option("--goals", o->goals, "number of goals (default 2 quick, 4 full)")->check(CLI::Range(1, 50));
  app.add_option("--max-estimate-error-mm", o->max_estimate_mm,
                 "also fail when ftwire-shape's live estimate at a goal is off by more (0 = not gated)")
      ->check(CLI::Range(0.0, 1e3));
  app.add_flag("--no-fusion", o->no_fusion, "feedback and live shape from the wrench alone (no pose fusion)");
  app.add_option("--pose-std-mm", o->pose_std_mm, "sigma of the measured gripper pose for the fusion, mm")
      ->check(CLI::Range(1e-3, 1e3));
  app.add_option("--pose-std-deg", o->pose_std_deg, "sigma of its rotation, degrees")
      ->check(CLI::Range(1e-4, 90.0));
  auto* secure = app.add_option("--secure", o->pki_dir,
                                "DDS Security: every process with its own identity from this "
                                "deploy/security/make-pki.sh folder (no folder: a fresh PKI in a temporary "
                                "folder, deleted afterwards)")
                     ->expected(0, 1);
  return [o, secure] {
    o->secure = secure->count() > 0;
    return Demo(*o).run();
  };
});

}  // namespace
}  // namespace ftwire::cli
