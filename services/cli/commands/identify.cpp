/// `ftwire identify`: identification of the wire parameters η = (c1, c2, c3, L).
///
///   ftwire identify --from FILE [--seed N] [--cost absolute|differential] [--round]
///                   [--config FILE.json] [--max-samples N]
///   ftwire identify --excite [--domain N] [--seed N] [--poses N] [--dwell S] [--timeout S] ...
///
/// Offline mode (--from): runs the estimator on a recorded CSV (layout in
/// ftwire/identification/csv.hpp) and prints one JSON object
///   {"c":[c1,c2,c3],"L":x,"sigma_c":[3],"sigma_L":x,"converged":bool,"samples":n,"seconds":x,
///    "status":"ok"}
/// (N·m², m, s). Exit 0 with an estimate, 1 without one (status and message say why; c, L null).
///
/// Live mode (--excite): reads the current b (ArmState) and wire state a (WireState, valid
/// samples only), plans a short seeded random motion around b (identification/excitation.hpp:
/// workspace limits, every pose predicted stable with the nominal parameters), sends each pose
/// as a GripperCommand, waits until the arm reports it at rest (last_command_id matches,
/// moving false) and dwells there so that ftwire-identify samples at rest, returns to the start
/// pose, then waits for a converged WireParams published after the motion started and prints
/// the same JSON object as --from ("seconds" = wall time of the whole excitation, plus "poses"
/// and "method"). Exit 0 with a converged estimate, 1 otherwise (status says why: "timeout",
/// "not_converged", "no_arm", "no_wire_state", "plan_failed", "arm_refused", "arm_timeout").
/// The estimator options (--config, --cost, --round, --max-samples) belong to the service in
/// this mode and are ignored; --seed seeds the motion.
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command_registry.hpp"
#include "dds_options.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/identification/csv.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/identification/excitation.hpp"
#include "ftwire/identification/persistence.hpp"

namespace ftwire::cli {
namespace {

namespace id = ftwire::identification;

/// Options common to every identify mode (estimator configuration).
struct EstimatorArgs {
  std::string config_file;            ///< JSON EstimatorConfig (fields optional)
  std::optional<std::uint64_t> seed;  ///< overrides the config's seed
  std::string cost;                   ///< "absolute" | "differential" (overrides the config)
  bool round = false;                 ///< c2 = c3
  std::optional<int> max_samples;     ///< overrides the config's window

  void add_to(CLI::App& app) {
    app.add_option("--config", config_file, "estimator configuration (JSON, see ftwire/identification)")
        ->check(CLI::ExistingFile);
    app.add_option("--seed", seed, "seed of the particle swarm (same seed, same data: same result)");
    app.add_option("--cost", cost, "identification cost")->check(CLI::IsMember({"absolute", "differential"}));
    app.add_flag("--round", round, "round wire: enforce c2 = c3");
    app.add_option("--max-samples", max_samples, "use at most the last N samples (0 = all)")
        ->check(CLI::NonNegativeNumber);
  }

  /// Builds the config; throws std::runtime_error with a one-line reason.
  [[nodiscard]] id::EstimatorConfig config() const {
    id::EstimatorConfig cfg;
    if (!config_file.empty()) {
      std::ifstream in(config_file);
      std::stringstream ss;
      ss << in.rdbuf();
      cfg = id::config_from_json_text(ss.str());
    }
    if (seed) cfg.seed = *seed;
    if (cost == "absolute") cfg.cost.kind = id::CostKind::kAbsolute;
    if (cost == "differential") cfg.cost.kind = id::CostKind::kDifferential;
    if (round) cfg.round = true;
    if (max_samples) cfg.max_samples = *max_samples;
    if (auto e = cfg.validate()) throw std::runtime_error("config: " + *e);
    return cfg;
  }
};

nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const id::Estimate& e) {
  nlohmann::json j;
  if (e.ok()) {
    j["c"] = {e.c[0], e.c[1], e.c[2]};
    j["L"] = e.L;
    j["sigma_c"] = {number_or_null(e.sigma_c[0]), number_or_null(e.sigma_c[1]), number_or_null(e.sigma_c[2])};
    j["sigma_L"] = number_or_null(e.sigma_L);
  } else {
    j["c"] = nullptr;
    j["L"] = nullptr;
    j["sigma_c"] = nullptr;
    j["sigma_L"] = nullptr;
  }
  j["converged"] = e.converged;
  j["samples"] = e.samples;
  j["seconds"] = e.seconds;
  j["status"] = std::string(id::to_string(e.status));
  if (!e.ok()) j["message"] = e.message;
  return j;
}

int run_from_file(const std::string& file, const EstimatorArgs& args) {
  const id::EstimatorConfig cfg = args.config();
  const id::CsvReadResult csv = id::read_samples_csv_file(file);
  if (!csv.ok) {
    std::cerr << "ftwire identify: " << csv.error << "\n";
    return 1;
  }
  const id::Estimate e = id::identify(csv.samples, cfg);
  std::cout << to_json(e).dump() << std::endl;
  if (!e.ok()) {
    std::cerr << "ftwire identify: " << id::to_string(e.status) << ": " << e.message << "\n";
    return 1;
  }
  return 0;
}

/// Options of the live mode (--excite).
struct ExciteArgs {
  DdsOptions dds;
  id::ExcitationOptions plan{};
  std::vector<double> nominal_c{0.042, 0.055, 0.055};  ///< N·m²
  double nominal_length = 0.82;                        ///< m
  double dwell_s = 1.0;            ///< time at rest at each pose (≥ the service's settle_s + window_s)
  double pose_timeout_s = 20.0;    ///< per pose: command accepted and arm at rest
  double timeout_s = 30.0;         ///< after the motion: converged WireParams
  double start_timeout_s = 10.0;   ///< arm state, wire state and command reader discovered
  double max_linear_speed = 0.0;   ///< m/s, 0 = driver default
  double max_angular_speed = 0.0;  ///< rad/s, 0 = driver default
  bool no_return = false;
  bool enabled = false;  ///< --excite given

  void add_to(CLI::App& app) {
    dds.add_to(app);
    app.add_option("--poses", plan.poses, "excite: number of target poses")->check(CLI::Range(1, 1000));
    app.add_option("--step-translation", plan.step_translation_m, "excite: max translation per step (m)")
        ->check(CLI::Range(0.0, 1.0));
    app.add_option("--step-rotation", plan.step_rotation_rad, "excite: max rotation per step (rad)")
        ->check(CLI::Range(0.0, 3.14));
    app.add_option("--max-translation", plan.max_translation_m,
                   "excite: workspace, max distance from the start position (m)")
        ->check(CLI::Range(1e-6, 10.0));
    app.add_option("--max-rotation", plan.max_rotation_rad,
                   "excite: workspace, max angle from the start orientation (rad)")
        ->check(CLI::Range(1e-6, 3.14));
    app.add_option("--nominal-c", nominal_c,
                   "excite: nominal stiffness c1 c2 c3 (N·m²) for the stability check")
        ->expected(3);
    app.add_option("--nominal-length", nominal_length, "excite: nominal length (m)")
        ->check(CLI::Range(1e-3, 100.0));
    app.add_option("--dwell", dwell_s, "excite: seconds at rest at each pose")->check(CLI::Range(0.0, 60.0));
    app.add_option("--pose-timeout", pose_timeout_s, "excite: seconds for the arm to reach a pose")
        ->check(CLI::Range(0.1, 600.0));
    app.add_option("--timeout", timeout_s,
                   "excite: seconds to wait for converged parameters after the motion")
        ->check(CLI::Range(0.0, 3600.0));
    app.add_option("--max-linear-speed", max_linear_speed, "excite: m/s (0 = driver default)")
        ->check(CLI::Range(0.0, 10.0));
    app.add_option("--max-angular-speed", max_angular_speed, "excite: rad/s (0 = driver default)")
        ->check(CLI::Range(0.0, 10.0));
    app.add_flag("--no-return", no_return, "excite: stay at the last pose instead of returning to the start");
  }
};

using Clock = std::chrono::steady_clock;

/// Prints the result object of --excite and returns the exit code.
int excite_result(const std::string& status, const std::optional<wire_msgs::msg::WireParams>& p,
                  double seconds, int poses, const std::string& message = "") {
  nlohmann::json j;
  if (p) {
    j["c"] = {p->c()[0], p->c()[1], p->c()[2]};
    j["L"] = p->length();
    j["sigma_c"] = {number_or_null(p->sigma_c()[0]), number_or_null(p->sigma_c()[1]),
                    number_or_null(p->sigma_c()[2])};
    j["sigma_L"] = number_or_null(p->sigma_length());
    j["converged"] = p->converged();
    j["samples"] = p->samples();
    j["method"] = p->method();
  } else {
    j["c"] = nullptr;
    j["L"] = nullptr;
    j["sigma_c"] = nullptr;
    j["sigma_L"] = nullptr;
    j["converged"] = false;
    j["samples"] = 0;
  }
  j["seconds"] = seconds;
  j["poses"] = poses;
  j["status"] = status;
  if (!message.empty()) j["message"] = message;
  std::cout << j.dump() << std::endl;
  if (!message.empty()) std::cerr << "ftwire identify: " << status << ": " << message << "\n";
  return status == "ok" ? 0 : 1;
}

int run_excite(const ExciteArgs& args, std::uint64_t seed) {
  namespace msg = wire_msgs::msg;
  const auto t0 = Clock::now();
  const std::int64_t start_ns = dds::now_ns();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  auto participant = args.dds.make_participant("ftwire-identify-excite");
  // Valid wire states (flags == 0, finite) received while the arm reported rest.
  std::mutex mutex;
  std::vector<geometry::Vec6> at_rest;
  std::optional<msg::ArmState> arm;
  dds::Subscriber<msg::ArmStatePubSubType> arm_sub(participant, dds::topics::kArmState,
                                                   dds::Role::kSensorStream,
                                                   [&](const msg::ArmState& m, const dds::SampleMeta&) {
                                                     std::lock_guard lock(mutex);
                                                     if (m.moving()) at_rest.clear();
                                                     arm = m;
                                                   });
  dds::Subscriber<msg::WireStatePubSubType> state_sub(
      participant, dds::topics::kWireState, dds::Role::kSensorStream,
      [&](const msg::WireState& m, const dds::SampleMeta&) {
        const geometry::Vec6 a = dds::from_array(m.a());
        if (!estimation::wire_flags::is_valid(m.flags()) || !a.allFinite()) return;
        std::lock_guard lock(mutex);
        if (arm && !arm->moving()) at_rest.push_back(a);
      });
  dds::Subscriber<msg::WireParamsPubSubType> params_sub(participant, dds::topics::kParams,
                                                        dds::Role::kLatched);
  dds::Publisher<msg::GripperCommandPubSubType> command_pub(participant, dds::topics::kGripperCommand,
                                                            dds::Role::kCommand);

  // 1. Current pose and wire state.
  const auto start_deadline = t0 + std::chrono::duration<double>(args.start_timeout_s);
  if (!command_pub.wait_for_readers(1,
                                    std::chrono::milliseconds(static_cast<int>(args.start_timeout_s * 1000))))
    return excite_result("no_arm", std::nullopt, elapsed(), 0,
                         "no reader of " + std::string(dds::topics::kGripperCommand) + " on DDS domain " +
                             std::to_string(args.dds.domain));
  geometry::Vec6 a0 = geometry::Vec6::Zero();
  geometry::Pose b0 = geometry::Pose::Identity();
  for (;;) {
    {
      std::lock_guard lock(mutex);
      if (arm && !arm->moving() && at_rest.size() >= 10) {
        for (const auto& a : at_rest) a0 += a;
        a0 /= static_cast<double>(at_rest.size());
        b0 = dds::from_msg(arm->b());
        break;
      }
    }
    if (Clock::now() > start_deadline) {
      const bool have_arm = arm_sub.received() > 0;
      return excite_result(
          have_arm ? "no_wire_state" : "no_arm", std::nullopt, elapsed(), 0,
          have_arm ? "fewer than 10 valid wire states with the arm at rest" : "no arm state received");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  // 2. Plan.
  rod::WireParams nominal;
  nominal.c = geometry::Vec3(args.nominal_c[0], args.nominal_c[1], args.nominal_c[2]);
  nominal.L = args.nominal_length;
  id::ExcitationOptions opt = args.plan;
  opt.seed = seed;
  const id::ExcitationPlan plan = id::plan_excitation(nominal, a0, b0, opt);
  if (!plan.ok) return excite_result("plan_failed", std::nullopt, elapsed(), 0, plan.error);
  std::vector<geometry::Pose> targets;
  for (const auto& p : plan.poses) targets.push_back(p.b);
  if (!args.no_return) targets.push_back(b0);

  // 3. Execute: command, wait until accepted and at rest, dwell.
  auto next_id = static_cast<std::uint64_t>(start_ns / 1000);
  int reached = 0;
  for (const auto& target : targets) {
    const std::uint64_t command_id = ++next_id;
    msg::GripperCommand c;
    c.request_id(command_id);
    c.target(dds::to_msg(target));
    c.max_linear_speed(args.max_linear_speed);
    c.max_angular_speed(args.max_angular_speed);
    const auto deadline = Clock::now() + std::chrono::duration<double>(args.pose_timeout_s);
    auto last_send = Clock::time_point{};
    bool at_target = false;
    while (!at_target) {
      std::optional<msg::ArmState> a;
      {
        std::lock_guard lock(mutex);
        a = arm;
      }
      const bool accepted = a && a->last_command_id() == command_id;
      if (accepted && a->status() != "ok" && !a->status().empty())
        return excite_result("arm_refused", std::nullopt, elapsed(), reached,
                             "pose " + std::to_string(reached + 1) + ": " + a->status());
      if (accepted && !a->moving()) {
        at_target = true;
        break;
      }
      // (Re-)send until the arm echoes the id: the first sample can be lost during discovery.
      if (!accepted && Clock::now() - last_send > std::chrono::milliseconds(500)) {
        c.header().stamp(dds::to_msg_time(dds::now_ns()));
        command_pub.publish(c);
        last_send = Clock::now();
      }
      if (Clock::now() > deadline)
        return excite_result("arm_timeout", std::nullopt, elapsed(), reached,
                             "pose " + std::to_string(reached + 1) + " not reached within " +
                                 std::to_string(args.pose_timeout_s) + " s");
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(args.dwell_s));
    ++reached;
  }

  // 4. Wait for a converged estimate published after the excitation started.
  std::optional<msg::WireParams> latest;
  const auto end = Clock::now() + std::chrono::duration<double>(args.timeout_s);
  for (;;) {
    for (auto& p : params_sub.take_all()) {
      if (dds::from_msg_time(p.header().stamp()) >= start_ns) latest = p;
    }
    if (latest && latest->converged()) return excite_result("ok", latest, elapsed(), reached);
    if (Clock::now() > end) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (latest)
    return excite_result("not_converged", latest, elapsed(), reached,
                         "the last estimate is not converged (" + latest->method() + ")");
  return excite_result("timeout", std::nullopt, elapsed(), reached,
                       "no wire parameters from ftwire-identify within " + std::to_string(args.timeout_s) +
                           " s after the motion");
}

std::function<int()> setup_identify(CLI::App& app) {
  app.description(
      "identify the wire's stiffness c and length L (offline from a recording: --from; live, moving the "
      "second gripper while ftwire-identify samples: --excite)");
  auto args = std::make_shared<EstimatorArgs>();
  auto excite = std::make_shared<ExciteArgs>();
  auto from = std::make_shared<std::string>();
  args->add_to(app);
  excite->add_to(app);
  auto* from_opt =
      app.add_option("--from", *from, "recorded CSV (t,tau_x..f_z,b_px..b_qw)")->check(CLI::ExistingFile);
  auto* excite_opt = app.add_flag("--excite", excite->enabled,
                                  "command a short random motion of the second gripper and report the "
                                  "estimate of ftwire-identify");
  excite_opt->excludes(from_opt);
  return [args, excite, from, from_opt, excite_opt]() -> int {
    if (from_opt->count() > 0) return run_from_file(*from, *args);
    if (excite_opt->count() > 0) {
      if (auto e = excite->plan.validate()) {
        std::cerr << "ftwire identify: " << *e << "\n";
        return 2;
      }
      return run_excite(*excite, args->seed.value_or(1));
    }
    std::cerr << "ftwire identify: choose a mode: --from FILE or --excite\n";
    return 2;
  };
}

FTWIRE_COMMAND("identify", setup_identify);

}  // namespace
}  // namespace ftwire::cli
