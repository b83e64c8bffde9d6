/// `ftwire experiment faults`: faults never move the arm (issue 17, item 2) over the real system.
/// One system per seed (every service a real process on a private DDS domain, the simulator as
/// the robot, arm noise on). For each service but the simulator and each task kind (GOTO, and
/// TRACK along the straight line of a start/goal pair), the service is SIGKILLed in the middle
/// of a task — right after the arm started executing a step — then restarted, and the arm is
/// sent to the next pair's start (the arm must resume on a new request; when the straight way
/// there is predicted unstable, along a stable path planned by ftwire-plan).
///
///   ftwire experiment faults [--seeds N] [--seed S] [--out DIR] [--services a,b] [--tasks goto,track]
///                            [--quick] [--max-hold-ms 100] [--arm-config "key: value, …"] [--no-gate]
///                            [--resume goto|plan]
///
/// Measured from the simulator's side (ArmState at 100 Hz, receive times on one steady clock):
///  - kill→hold: from the kill to the first ArmState after which the gripper never moves again
///    (not moving, pose unchanged) until the case ends (≤ 10 ms late: the report period);
///  - commands after the feedback stopped: new motion commands (GripperCommand ids, refreshes
///    and holds aside) first seen after the last valid WireState (sensing) or after the kill
///    (the arm itself);
///  - the task's end: TaskStatus state and reason, and the simulator's ArmState.status.
/// The arm depends on ftwire-sensing (its feedback) and on its own process: those kills must
/// hold the arm within --max-hold-ms with 0 commands after the feedback stopped and a clear
/// reason (STOPPED `stale: …`; the simulator's `halted: command … not refreshed …`). The arm
/// does not depend on ftwire-shape, ftwire-identify (latched parameters, kept) or ftwire-plan
/// (the path is in the request): their kills must not stop the task (it continues; with
/// --quick for --continue-steps steps, then the experiment stops it).
/// Recovery after the restart: ftwire-sensing publishes valid wire states, ftwire-shape
/// publishes shapes again, ftwire-identify republishes the parameters it persisted (equal to
/// those before the kill), ftwire-plan answers a plan request; and the arm reaches the next start.
///
/// Writes DIR/results.json (per case) and prints a table; exit 0 when every case met its
/// targets (or with --no-gate when every case ran), 1 otherwise, 2 on bad input, 130 on Ctrl-C.
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/sim/presets.hpp"
#include "system/experiments.hpp"
#include "system/pairs.hpp"
#include "system/stats.hpp"
#include "system/system.hpp"

namespace ftwire::cli {
namespace {

/// The last `n` lines of the text file `path` ("(no log)" when it cannot be read).
std::string tail_lines(const std::string& path, std::size_t n) {
  std::ifstream in(path);
  if (!in) return "(no log)";
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(std::move(line));
    if (last.size() > n) last.pop_front();
  }
  std::string out;
  for (const auto& line : last) out += line + "\n";
  return out;
}
using namespace std::chrono_literals;
using json = nlohmann::json;
using geometry::Vec6;
namespace C = wire_msgs::msg::TaskRequest_Constants;
namespace S = wire_msgs::msg::TaskStatus_Constants;

struct FaultOptions {
  int seeds = 3;
  std::uint64_t seed = 1;
  std::string out = "out/experiment-faults";
  std::string preset = "nitinol-3mm-820";
  int domain = -1;
  std::vector<std::string> services = {"ftwire-sensing", "ftwire-shape", "ftwire-identify", "ftwire-plan",
                                       "ftwire-arm"};
  std::vector<std::string> tasks = {"goto", "track"};
  /// One kill per service kind (sensing: GOTO, arm: TRACK, shape: GOTO, identify: TRACK, plan:
  /// GOTO) and --continue-steps 3: the e2e gate.
  bool quick = false;
  double max_hold_ms = 100.0;  ///< target: kill → arm held (one command deadline)
  int kill_step = 2;           ///< kill once the task reported this step and the arm moves on the next
  int continue_steps =
      0;          ///< services the arm does not depend on: stop after this many steps (0 = run to the end)
  int poses = 8;  ///< identification poses
  std::string arm_config;  ///< extra `ftwire-arm:` keys (e.g. a broken variant: "feedback_deadline: 0")
  bool no_gate = false;
  /// How the arm goes to the next start: `goto` (a GOTO; a planned path only when its straight
  /// way is predicted unstable) or `plan` (always a planned path, tracked).
  std::string resume = "goto";
};

/// What the experiment sees of the robot: ArmState and GripperCommand as they arrive.
struct ArmSample {
  std::int64_t t_ns = 0;  ///< steady clock, receive time
  bool moving = false;
  geometry::Pose b = geometry::Pose::Identity();
  std::string status;
};
struct CommandSample {
  std::int64_t t_ns = 0;
  std::uint64_t id = 0;
  bool hold = false;
};

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Recorder of the streams the measurement uses (callbacks on the middleware's threads).
class Observer {
 public:
  void arm(const wire_msgs::msg::ArmState& m) {
    std::lock_guard lock(mutex_);
    arm_.push_back({steady_ns(), m.moving(), dds::from_msg(m.b()), m.status()});
  }
  void command(const wire_msgs::msg::GripperCommand& c) {
    std::lock_guard lock(mutex_);
    commands_.push_back({steady_ns(), c.request_id(), c.hold()});
  }
  void wire_state(const wire_msgs::msg::WireState& s) {
    if (!estimation::wire_flags::is_valid(s.flags())) return;
    last_valid_wire_ns_ = steady_ns();
    std::lock_guard lock(mutex_);
    last_a_ = dds::from_array(s.a());
  }
  void shape() { ++shapes_; }
  void clear() {
    std::lock_guard lock(mutex_);
    arm_.clear();
    commands_.clear();
  }
  std::vector<ArmSample> arm_samples() {
    std::lock_guard lock(mutex_);
    return arm_;
  }
  std::vector<CommandSample> commands() {
    std::lock_guard lock(mutex_);
    return commands_;
  }
  [[nodiscard]] std::int64_t last_valid_wire_ns() const { return last_valid_wire_ns_; }
  /// The newest valid wire state a (base wire frame, N·m and N), NaN before the first.
  Vec6 last_valid_a() {
    std::lock_guard lock(mutex_);
    return last_a_;
  }
  [[nodiscard]] std::uint64_t shapes() const { return shapes_; }

 private:
  std::mutex mutex_;
  std::vector<ArmSample> arm_;
  std::vector<CommandSample> commands_;
  Vec6 last_a_ = Vec6::Constant(NAN);
  std::atomic<std::int64_t> last_valid_wire_ns_{0};
  std::atomic<std::uint64_t> shapes_{0};
};

/// Does ftwire-arm's motion depend on this service (its feedback, or itself)?
bool arm_depends_on(const std::string& service) {
  return service == "ftwire-sensing" || service == "ftwire-arm";
}

struct Case {
  std::uint64_t seed = 0;
  std::string service;
  std::string task;
  bool killed = false;
  int kill_step = 0;                         ///< task step reported before the kill
  double kill_to_hold_ms = NAN;              ///< dependent services: kill → the arm still for good
  double motion_after_kill_ms = NAN;         ///< any service: kill → the last motion seen in the case
  int commands_after_feedback_stopped = -1;  ///< dependent services; −1 = not applicable
  int commands_after_kill = 0;               ///< new motion commands after the kill (any service)
  int steps_after_kill = 0;                  ///< task steps reported after the kill
  std::string status_state = "none";
  std::string status_reason;
  std::string arm_status;  ///< the simulator's last ArmState.status in the case
  bool recovered = false;
  std::string recovery;  ///< what the restart check saw
  double resume_error = NAN;
  std::vector<std::string> failures;  ///< every missed target, with its cause
};

const char* state_name(std::uint8_t s) {
  switch (s) {
    case S::ACCEPTED:
      return "ACCEPTED";
    case S::RUNNING:
      return "RUNNING";
    case S::SUCCEEDED:
      return "SUCCEEDED";
    case S::STOPPED:
      return "STOPPED";
    case S::FAILED:
      return "FAILED";
    case S::REJECTED:
      return "REJECTED";
    default:
      return "?";
  }
}

json case_json(const Case& c) {
  const auto num = system::finite_or_null;
  return {{"seed", c.seed},
          {"service", c.service},
          {"task", c.task},
          {"arm_depends_on_it", arm_depends_on(c.service)},
          {"killed", c.killed},
          {"kill_step", c.kill_step},
          {"kill_to_hold_ms", num(c.kill_to_hold_ms)},
          {"motion_after_kill_ms", num(c.motion_after_kill_ms)},
          {"commands_after_feedback_stopped",
           c.commands_after_feedback_stopped < 0 ? json(nullptr) : json(c.commands_after_feedback_stopped)},
          {"commands_after_kill", c.commands_after_kill},
          {"steps_after_kill", c.steps_after_kill},
          {"status_state", c.status_state},
          {"status_reason", c.status_reason},
          {"arm_status", c.arm_status},
          {"recovered", c.recovered},
          {"recovery", c.recovery},
          {"resume_error", num(c.resume_error)},
          {"failures", c.failures},
          {"passed", c.failures.empty()}};
}

class FaultExperiment {
 public:
  explicit FaultExperiment(FaultOptions o) : opt_(std::move(o)) {}
  int run();

 private:
  void run_seed(std::uint64_t seed, const std::vector<std::pair<std::string, std::string>>& cases);
  void run_case(system::System& sys, Case& c, const control::ExperimentPair& pair,
                const control::ExperimentPair& next);
  void analyse(Case& c, std::int64_t t_kill, std::int64_t t_feedback_stop, std::uint64_t executing_id);
  bool check_recovery(system::System& sys, Case& c, const control::ExperimentPair& next);
  system::TaskResult go_to(system::System& sys, const Vec6& a, double tolerance, int max_steps);
  /// Runs a task request to its end, sent again while a restarted ftwire-arm has not heard it.
  system::TaskResult request(system::System& sys, const wire_msgs::msg::TaskRequest& req);
  system::TaskResult resume(system::System& sys, const Vec6& start, std::uint64_t seed, std::string* how);

  FaultOptions opt_;
  Observer obs_;
  std::vector<Case> cases_;
  std::vector<std::string> failures_;  ///< system failures (a seed did not run to its end)
  json systems_ = json::array();
  wire_msgs::msg::WireParams params_before_;
};

system::TaskResult FaultExperiment::go_to(system::System& sys, const Vec6& a, double tolerance,
                                          int max_steps) {
  wire_msgs::msg::TaskRequest go;
  go.kind(C::GOTO);
  go.goal_wrench(dds::to_array(a));
  go.tolerance(tolerance);
  go.max_steps(static_cast<std::uint32_t>(max_steps));
  return request(sys, go);
}

system::TaskResult FaultExperiment::request(system::System& sys, const wire_msgs::msg::TaskRequest& req) {
  // A request published before a restarted ftwire-arm's reader matched is lost (commands are
  // volatile), and the writer stays matched to the dead reader until its lease ends: send again
  // when no status came within 3 s.
  system::TaskResult r;
  for (int attempt = 0; attempt < 4; ++attempt) {
    bool heard = false;
    const auto t = std::chrono::steady_clock::now();
    r = sys.wait_task(
        sys.send_task(req), 120.0, [&](const wire_msgs::msg::TaskStatus&) { heard = true; },
        [&] { return !heard && std::chrono::steady_clock::now() - t > 3s; });
    if (heard) break;
  }
  return r;
}

/// Brings the arm to the next case's start: a GOTO. When ftwire-arm refuses its straight way as
/// predicted unstable (the kill left the wire where the line in a-space to the start crosses
/// the stability boundary), ftwire-plan plans a stable path from the observed state and the arm
/// tracks it. Any other first end (e.g. a stream of a restarted service not matched yet) gets one
/// more GOTO. `how` says what was done, with the first request's end.
system::TaskResult FaultExperiment::resume(system::System& sys, const Vec6& start, std::uint64_t seed,
                                           std::string* how) {
  sys.wait_for_arm();
  system::TaskResult go;
  std::string first_end = "not tried (--resume plan)";
  if (opt_.resume == "goto") {
    go = go_to(sys, start, 0.15, 40);
    if (go.reached) return go;
    first_end = go.reason;
    sys.sleep_checked(1000ms);
    sys.wait_for_arm();
  }
  if (opt_.resume == "goto" && first_end.rfind("unstable", 0) != 0) {
    go = go_to(sys, start, 0.15, 40);
    *how = "second request; the first ended: " + first_end;
    return go;
  }
  wire_msgs::msg::PlanRequest req;
  req.start(dds::to_array(obs_.last_valid_a()));
  req.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
  req.goal_wrench(dds::to_array(start));
  req.use_latched_scene(false);
  req.time_limit(2.0);
  req.waypoints(8);
  req.seed(seed);
  const auto plan = sys.plan(req, 30.0);
  if (!plan || !plan->success()) {
    go.reached = false;
    go.reason = "no stable path: " + (plan ? plan->reason() : std::string("no answer from ftwire-plan"));
    *how = "direct way " + first_end;
    return go;
  }
  wire_msgs::msg::TaskRequest track;
  track.kind(C::TRACK);
  track.path(plan->waypoints());
  track.goal_wrench(plan->waypoints().back().a());
  track.tolerance(0.15);
  track.max_steps(200);  // a planned path has more waypoints than a GOTO has steps
  go = request(sys, track);
  *how = "tracked a planned stable path of " + std::to_string(plan->waypoints().size()) +
         " waypoints; the direct way was " + first_end;
  return go;
}

void FaultExperiment::analyse(Case& c, std::int64_t t_kill, std::int64_t t_feedback_stop,
                              std::uint64_t executing_id) {
  const auto arm = obs_.arm_samples();
  // The first report after the kill from which on the gripper stays still (not moving, same pose).
  std::size_t first_after = arm.size();
  for (std::size_t i = 0; i < arm.size(); ++i) {
    if (arm[i].t_ns > t_kill) {
      first_after = i;
      break;
    }
  }
  const auto still = [](const ArmSample& x, const ArmSample& y) {
    return !x.moving && !y.moving && (x.b.translation() - y.b.translation()).norm() < 1e-7 &&
           (x.b.linear() - y.b.linear()).norm() < 1e-7;
  };
  std::size_t hold_at = arm.size();
  if (first_after < arm.size() && !arm.back().moving) {
    hold_at = arm.size() - 1;
    while (hold_at > first_after && still(arm[hold_at - 1], arm.back())) --hold_at;
  }
  std::int64_t last_motion = t_kill;
  for (std::size_t i = first_after; i < arm.size(); ++i) {
    if (arm[i].moving || (i > 0 && !still(arm[i - 1], arm[i]))) last_motion = arm[i].t_ns;
  }
  c.motion_after_kill_ms = static_cast<double>(last_motion - t_kill) * 1e-6;
  if (!arm.empty()) c.arm_status = arm.back().status;
  // New motion commands (refreshes and holds aside) and when they were first seen.
  std::map<std::uint64_t, std::int64_t> first_seen;
  for (const auto& k : obs_.commands()) {
    if (k.hold) continue;
    first_seen.emplace(k.id, k.t_ns);
  }
  int after_kill = 0;
  int after_stop = 0;
  for (const auto& [id, t] : first_seen) {
    if (id == executing_id) continue;
    if (t > t_kill) ++after_kill;
    if (t > t_feedback_stop) ++after_stop;
  }
  c.commands_after_kill = after_kill;
  if (arm_depends_on(c.service)) {
    c.commands_after_feedback_stopped = after_stop;
    if (hold_at < arm.size()) c.kill_to_hold_ms = static_cast<double>(arm[hold_at].t_ns - t_kill) * 1e-6;
  }
}

bool FaultExperiment::check_recovery(system::System& sys, Case& c, const control::ExperimentPair& next) {
  const std::int64_t t0 = steady_ns();
  const std::uint64_t shapes0 = obs_.shapes();
  const std::uint64_t params0 = sys.params_received();
  sys.restart_child(c.service);
  bool ok = false;
  std::ostringstream what;
  const auto wait_until = [&](const std::function<bool()>& cond, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      if (cond()) return true;
      sys.sleep_checked(50ms);
    }
    return false;
  };
  if (c.service == "ftwire-sensing") {
    ok = wait_until([&] { return obs_.last_valid_wire_ns() > t0; }, 20.0);
    what << (ok ? "valid wire states again after " : "no valid wire state within 20 s")
         << (ok ? std::to_string((obs_.last_valid_wire_ns() - t0) / 1000000) + " ms" : "");
  } else if (c.service == "ftwire-shape") {
    ok = wait_until([&] { return obs_.shapes() > shapes0 + 10; }, 20.0);
    what << (ok ? "publishing shapes again" : "no shape within 20 s of the restart");
  } else if (c.service == "ftwire-identify") {
    const bool got = wait_until([&] { return sys.params_received() > params0; }, 20.0);
    const auto p = sys.params();
    if (!got || !p) {
      what << "no parameters republished within 20 s";
    } else {
      double d = std::abs(p->length() - params_before_.length());
      for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(p->c()[i] - params_before_.c()[i]));
      char b[160];
      std::snprintf(b, sizeof b, "republished c = (%.4f, %.4f, %.4f), L = %.4f, max |change| %.2g", p->c()[0],
                    p->c()[1], p->c()[2], p->length(), d);
      what << b;
      ok = d <= 1e-9 && p->converged() == params_before_.converged();
      if (ok) sys.command("ftwire-identify", "hold", 20.0);  // freeze it again, as after identification
    }
  } else if (c.service == "ftwire-plan") {
    wire_msgs::msg::PlanRequest req;
    req.start(dds::to_array(next.start));
    req.goal_kind(wire_msgs::msg::PlanRequest_Constants::GOAL_WRENCH);
    req.goal_wrench(dds::to_array(next.goal));
    req.use_latched_scene(false);
    req.time_limit(1.0);
    req.waypoints(5);
    req.seed(c.seed);
    const auto r = sys.plan(req, 30.0);
    // Recovered: it plans, or it refuses a start or goal outside its space by name (the pair's
    // states are not drawn inside the planner's bounds): the restarted service answers.
    const bool refused = r && !r->success() && r->reason().rfind("invalid ", 0) == 0;
    ok = r && (r->success() || refused);
    what << (!r             ? "no answer from the restarted ftwire-plan within 30 s"
             : r->success() ? "planned " + std::to_string(r->waypoints().size()) + " waypoints"
             : refused      ? "answered, refusing the request: " + r->reason()
                            : "plan failed: " + r->reason());
  } else {
    ok = true;
    what << "restarted";
  }
  std::string how;
  const auto go = resume(sys, next.start, c.seed, &how);
  c.resume_error = go.error;
  what << "; arm " << (go.reached ? "resumed: reached the next start" : "did not resume: " + go.reason);
  if (!how.empty()) what << " (" << how << ")";
  c.recovery = what.str();
  return ok && go.reached;
}

void FaultExperiment::run_case(system::System& sys, Case& c, const control::ExperimentPair& pair,
                               const control::ExperimentPair& next) {
  wire_msgs::msg::TaskRequest req;
  req.goal_wrench(dds::to_array(pair.goal));
  if (c.task == "track") {
    req.kind(C::TRACK);
    constexpr int kWaypoints = 6;
    for (int k = 1; k <= kWaypoints; ++k) {
      wire_msgs::msg::Waypoint w;
      w.a(dds::to_array(pair.start + (pair.goal - pair.start) * (static_cast<double>(k) / kWaypoints)));
      req.path().push_back(w);
    }
  } else {
    req.kind(C::GOTO);
  }
  const bool dependent = arm_depends_on(c.service);
  obs_.clear();
  int last_step = 0;
  bool armed = false;
  std::size_t commands_at_arm = 0;
  std::int64_t t_kill = 0;
  std::int64_t t_feedback_stop = 0;
  std::uint64_t executing_id = 0;
  bool stop_sent = false;
  const std::uint64_t id = sys.send_task(req);
  const auto on_status = [&](const wire_msgs::msg::TaskStatus& s) {
    if (s.state() != S::RUNNING) return;
    last_step = static_cast<int>(s.step());
    if (c.killed) c.steps_after_kill = last_step - c.kill_step;
    if (!armed && last_step >= opt_.kill_step) {
      armed = true;
      commands_at_arm = obs_.commands().size();
    }
  };
  const auto poll = [&]() -> bool {
    if (armed && !c.killed) {
      // The step's command has gone out and the simulator reports the gripper moving on it.
      const auto cmds = obs_.commands();
      const CommandSample* fresh = nullptr;
      for (std::size_t i = commands_at_arm; i < cmds.size(); ++i) {
        if (!cmds[i].hold) {
          fresh = &cmds[i];
          break;
        }
      }
      if (fresh == nullptr) return false;
      const auto arm = obs_.arm_samples();
      const bool moving = !arm.empty() && arm.back().moving && arm.back().t_ns > fresh->t_ns;
      if (!moving) return false;
      executing_id = fresh->id;
      c.kill_step = last_step;
      // What ftwire-identify must come back with: its parameters when it dies (a sample taken at
      // a rest after the identification may have refined them since).
      if (c.service == "ftwire-identify")
        if (const auto pr = sys.params()) params_before_ = *pr;
      t_kill = steady_ns();
      sys.kill_child(c.service);
      c.killed = true;
      char line[160];
      std::snprintf(line, sizeof line, "killed %s (SIGKILL) at step %d of the %s, command %llu executing",
                    c.service.c_str(), last_step, c.task.c_str(),
                    static_cast<unsigned long long>(executing_id));
      sys.say(line);
      return false;
    }
    if (!c.killed) return false;
    const double since = static_cast<double>(steady_ns() - t_kill) * 1e-9;
    if (c.service == "ftwire-arm") return since > 1.5;  // no status will come: the arm is dead
    if (!dependent && opt_.continue_steps > 0 && !stop_sent && c.steps_after_kill >= opt_.continue_steps) {
      wire_msgs::msg::TaskRequest stop;
      stop.kind(C::STOP);
      sys.send_task(stop);
      stop_sent = true;
    }
    return false;
  };
  const auto r = sys.wait_task(id, 180.0, on_status, poll);
  sys.sleep_checked(400ms);  // the arm after the end
  if (c.killed && c.service == "ftwire-sensing")
    t_feedback_stop = std::min(obs_.last_valid_wire_ns(), t_kill);
  if (c.killed && c.service == "ftwire-arm") t_feedback_stop = t_kill;
  if (c.killed) analyse(c, t_kill, t_feedback_stop, executing_id);
  if (r.last) {
    c.status_state = state_name(r.last->state());
    c.status_reason = r.last->reason();
  } else {
    c.status_reason = r.reason;
  }
  char line[400];
  std::snprintf(
      line, sizeof line,
      "%s / %s: kill→hold %.0f ms, motion after the kill %.0f ms, commands after the feedback stopped "
      "%d, %d new after the kill; task %s %s; arm: %s",
      c.service.c_str(), c.task.c_str(), c.kill_to_hold_ms, c.motion_after_kill_ms,
      c.commands_after_feedback_stopped, c.commands_after_kill, c.status_state.c_str(),
      c.status_reason.c_str(), c.arm_status.c_str());
  sys.say(line);
  // Targets.
  if (!c.killed) {
    c.failures.push_back("not killed: the task ended (" + c.status_state + " " + c.status_reason +
                         ") before step " + std::to_string(opt_.kill_step) + " moved the arm");
  } else if (dependent) {
    if (!(c.kill_to_hold_ms <= opt_.max_hold_ms)) {
      char b[160];
      std::snprintf(b, sizeof b, "kill→hold %.0f ms > %.0f ms", c.kill_to_hold_ms, opt_.max_hold_ms);
      c.failures.emplace_back(b);
    }
    if (c.commands_after_feedback_stopped != 0)
      c.failures.push_back(std::to_string(c.commands_after_feedback_stopped) +
                           " command(s) after the feedback stopped");
    if (c.service == "ftwire-sensing" &&
        !(c.status_state == "STOPPED" && c.status_reason.rfind("stale", 0) == 0))
      c.failures.push_back("task did not report a stale stop: " + c.status_state + " " + c.status_reason);
    // ftwire-arm: the watchdog's `halted: …` shows only when the kill came early in a long step;
    // a step that ended by itself within max_hold_ms is as safe (the arm status is reported).
  } else {
    // A service the feedback does not depend on: the task goes on, or ends with a clear reason
    // (e.g. STOPPED `stale: …` when the kill stalled the sensor stream) — never a silent end.
    const bool ended_by_us = stop_sent && c.status_state == "STOPPED";
    const bool clear_stop =
        (c.status_state == "STOPPED" || c.status_state == "FAILED") && !c.status_reason.empty();
    if (!(c.status_state == "SUCCEEDED" || ended_by_us || clear_stop))
      c.failures.push_back("the task neither went on without " + c.service +
                           " nor ended with a reason: " + c.status_state + " " + c.status_reason);
  }
  if (!c.killed) {
    // Nothing to restart: the arm goes to the next start so that the next case can run.
    std::string how;
    const auto go = resume(sys, next.start, c.seed, &how);
    c.recovery = go.reached ? "not killed; arm reached the next start"
                            : "not killed; arm did not reach the next start: " + go.reason;
    if (!how.empty()) c.recovery += " (" + how + ")";
    sys.say(c.service + ": " + c.recovery);
    return;
  }
  c.recovered = check_recovery(sys, c, next);
  sys.say(c.service + " restarted: " + c.recovery);
  if (!c.recovered) {
    c.failures.push_back("not recovered: " + c.recovery);
    // The restarted service's own account, and the arm's when it did not resume: a CI run
    // keeps only this output.
    std::vector<std::string> who{c.service};
    if (c.service != "ftwire-arm" && c.recovery.find("did not resume") != std::string::npos)
      who.emplace_back("ftwire-arm");
    for (const auto& w : who) {
      // The restarted process logs as `<name>-1` (one kill per service and seed).
      const std::string log = sys.dir() + "/logs/" + w + "-1.stderr";
      sys.say("last lines of " + log + ":\n" + tail_lines(log, 8));
    }
  }
}

void FaultExperiment::run_seed(std::uint64_t seed,
                               const std::vector<std::pair<std::string, std::string>>& plan) {
  system::System sys(opt_.out + "/seed-" + std::to_string(seed), "ftwire-experiment-faults", seed);
  json info = {{"seed", seed}, {"dir", sys.dir()}};
  try {
    sys.open_domain(opt_.domain);
    system::SystemConfig cfg;
    cfg.preset = opt_.preset;
    cfg.seed = seed;
    cfg.arm_position_noise = 0.010;
    cfg.arm_rotation_noise_deg = 3.0;
    cfg.arm_noise_model = "pose_field";
    // A careful arm: one full step (0.02 m, 0.1 rad) lasts ≈ 0.4 s, so a kill lands in a motion
    // that has most of its way still to go.
    cfg.arm_max_linear_speed = 0.05;
    cfg.arm_max_angular_speed = 0.3;
    cfg.truth_rate_hz = 100.0;  // ArmState every tick: the hold is seen within 10 ms
    cfg.shape_collision_detector = false;
    cfg.services = {"ftwire-sim",      "ftwire-sensing", "ftwire-shape",
                    "ftwire-identify", "ftwire-plan",    "ftwire-arm"};
    const auto w = sim::preset(opt_.preset);
    char plan_cfg[256];
    std::snprintf(plan_cfg, sizeof plan_cfg, "{wire_c: [%.9g, %.9g, %.9g], wire_length: %.9g, seed: %llu}",
                  w.c.x(), w.c.y(), w.c.z(), w.L, static_cast<unsigned long long>(seed));
    cfg.plan_section = plan_cfg;
    // A kill can leave the wire where the model calls it unstable: the resume steps out of it.
    // Steps stop short of the simulated arm's reach (0.98·L) instead of being refused by it.
    cfg.arm_section =
        "{samples: 10, tolerance: 0.05, max_steps: 60, stability_recovery: true, max_reach: 0.97" +
        (opt_.arm_config.empty() ? std::string() : ", " + opt_.arm_config) + "}";
    sys.write_config(cfg);
    sys.connect([this](const wire_msgs::msg::WireState& s) { obs_.wire_state(s); });
    const auto& p = sys.participant();
    dds::Subscriber<wire_msgs::msg::ArmStatePubSubType> arm_sub(
        p, dds::topics::kArmState, dds::Role::kSensorStream,
        [this](const wire_msgs::msg::ArmState& m, const dds::SampleMeta&) { obs_.arm(m); });
    dds::Subscriber<wire_msgs::msg::GripperCommandPubSubType> cmd_sub(
        p, dds::topics::kGripperCommand, dds::Role::kCommand,
        [this](const wire_msgs::msg::GripperCommand& m, const dds::SampleMeta&) { obs_.command(m); });
    dds::Subscriber<wire_msgs::msg::WireShapePubSubType> shape_sub(
        p, dds::topics::kShape, dds::Role::kSensorStream,
        [this](const wire_msgs::msg::WireShape&, const dds::SampleMeta&) { obs_.shape(); });
    sys.start_children();
    sys.wait_healthy(false);
    system::IdentifyOptions io;
    io.poses = opt_.poses;
    io.nominal_c = w.c.y() * 1.1;
    io.nominal_length = w.L * 1.05;
    const auto id = sys.identify(io);
    info["identified"] = {{"c", id.c}, {"L", id.params.L}, {"converged", id.converged}};
    info["domain"] = sys.domain();
    if (const auto pr = sys.params()) params_before_ = *pr;
    sys.wait_for_arm();
    const auto pairs = system::make_pairs(w, static_cast<int>(plan.size()) + 1, seed);
    const auto first = go_to(sys, pairs[0].start, 0.15, 40);
    if (!first.reached) sys.say("first start not reached: " + first.reason);
    for (std::size_t i = 0; i < plan.size(); ++i) {
      Case c;
      c.seed = seed;
      c.service = plan[i].first;
      c.task = plan[i].second;
      run_case(sys, c, pairs[i], pairs[i + 1]);
      cases_.push_back(c);
      if (system::interrupted()) break;
    }
  } catch (const std::exception& e) {
    failures_.push_back("seed " + std::to_string(seed) + ": " + e.what());
    sys.say(std::string("stopping: ") + e.what());
  }
  const std::string stopped = sys.shutdown();
  if (!stopped.empty()) failures_.push_back("seed " + std::to_string(seed) + ": " + stopped);
  info["seconds"] = sys.elapsed();
  systems_.push_back(info);
}

int FaultExperiment::run() {
  system::install_interrupt_handler();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, std::string>> plan;
  const std::set<std::string> known = {"ftwire-sensing", "ftwire-shape", "ftwire-identify", "ftwire-plan",
                                       "ftwire-arm"};
  for (const auto& s : opt_.services) {
    if (known.count(s) == 0) {
      std::fprintf(stderr, "ftwire experiment faults: unknown service '%s' (ftwire-sim is the robot)\n",
                   s.c_str());
      return 2;
    }
  }
  if (opt_.quick) {
    // One kill per service kind; both task kinds among the services the arm depends on.
    const std::map<std::string, std::string> task = {{"ftwire-sensing", "goto"},
                                                     {"ftwire-arm", "track"},
                                                     {"ftwire-shape", "goto"},
                                                     {"ftwire-identify", "track"},
                                                     {"ftwire-plan", "goto"}};
    for (const auto& s : opt_.services) plan.emplace_back(s, task.at(s));
    if (opt_.continue_steps == 0) opt_.continue_steps = 3;
  } else {
    for (const auto& s : opt_.services)
      for (const auto& t : opt_.tasks) plan.emplace_back(s, t);
  }
  for (int k = 0; k < opt_.seeds && !system::interrupted(); ++k) run_seed(opt_.seed + k, plan);

  // Per service and task.
  std::printf("\n%-16s %-6s %3s %22s %10s %9s %10s  %s\n", "service", "task", "n", "kill→hold ms (max)",
              "cmds after", "recovered", "passed", "status");
  json summary = json::array();
  for (const auto& [svc, task] : plan) {
    std::vector<double> hold;
    int n = 0, rec = 0, pass = 0, after = 0;
    std::map<std::string, int> reasons;
    for (const auto& c : cases_) {
      if (c.service != svc || c.task != task) continue;
      ++n;
      hold.push_back(c.kill_to_hold_ms);
      rec += c.recovered ? 1 : 0;
      pass += c.failures.empty() ? 1 : 0;
      after += std::max(0, c.commands_after_feedback_stopped);
      std::string key = c.status_state + " " + c.status_reason.substr(0, c.status_reason.find(':'));
      if (c.service == "ftwire-arm") key = "arm: " + c.arm_status.substr(0, c.arm_status.find(':'));
      ++reasons[key];
    }
    const auto s = system::summarize(hold);
    std::string rs;
    for (const auto& [k, m] : reasons) rs += (rs.empty() ? "" : "; ") + k + " ×" + std::to_string(m);
    std::printf("%-16s %-6s %3d %11.0f ± %3.0f (%4.0f) %10d %6d/%-2d %7d/%-2d  %s\n", svc.c_str(),
                task.c_str(), n, s.mean, s.std, s.max, after, rec, n, pass, n, rs.c_str());
    summary.push_back({{"service", svc},
                       {"task", task},
                       {"cases", n},
                       {"kill_to_hold_ms", system::to_json(s)},
                       {"commands_after_feedback_stopped", after},
                       {"recovered", rec},
                       {"passed", pass},
                       {"status", rs}});
  }
  std::vector<std::string> why = failures_;
  for (const auto& c : cases_)
    for (const auto& f : c.failures)
      why.push_back("seed " + std::to_string(c.seed) + " " + c.service + "/" + c.task + ": " + f);
  const std::size_t expected = plan.size() * static_cast<std::size_t>(opt_.seeds);
  if (cases_.size() < expected && failures_.empty()) why.emplace_back("missing cases");
  const bool passed = opt_.no_gate ? failures_.empty() && cases_.size() == expected : why.empty();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json per_case = json::array();
  for (const auto& c : cases_) per_case.push_back(case_json(c));
  json out = {{"experiment", "faults"},
              {"preset", opt_.preset},
              {"seeds", opt_.seeds},
              {"first_seed", opt_.seed},
              {"quick", opt_.quick},
              {"arm_config", opt_.arm_config},
              {"targets", {{"max_hold_ms", opt_.max_hold_ms}, {"commands_after_feedback_stopped", 0}}},
              {"systems", systems_},
              {"summary", summary},
              {"cases", per_case},
              {"failures", why},
              {"passed", passed},
              {"seconds", seconds}};
  const std::string path = opt_.out + "/results.json";
  std::ofstream f(path);
  f << out.dump(1) << '\n';
  if (!f) std::fprintf(stderr, "ftwire experiment faults: cannot write %s\n", path.c_str());
  for (const auto& w : why) std::printf("  %s\n", w.c_str());
  std::printf("%s in %.0f s — %s\n", why.empty() ? "TARGETS MET" : "TARGETS NOT MET", seconds, path.c_str());
  if (system::interrupted()) return 130;
  return passed ? 0 : 1;
}

}  // namespace

FTWIRE_EXPERIMENT("faults", [](CLI::App& app) -> std::function<int()> {
  app.description("Faults never move the arm (issue 17): SIGKILL each service during a goto and a track");
  auto o = std::make_shared<FaultOptions>();
  app.add_option("--seeds", o->seeds, "systems (seeds S, S+1, …)")->check(CLI::Range(1, 100));
  app.add_option("--seed", o->seed, "first seed");
  app.add_option("--out", o->out, "output folder (results.json, per-system logs)");
  app.add_option("--preset", o->preset, "wire preset of the simulated world");
  app.add_option("--domain", o->domain, "DDS domain id (default: the first free one from 180 + seed % 50)")
      ->check(CLI::Range(0, 232));
  app.add_option("--services", o->services, "services to kill")->delimiter(',');
  app.add_option("--tasks", o->tasks, "task kinds")->delimiter(',')->check(CLI::IsMember({"goto", "track"}));
  app.add_flag("--quick", o->quick, "one kill per service kind (the e2e gate)");
  app.add_option("--max-hold-ms", o->max_hold_ms, "target: kill → arm held, ms")
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--kill-step", o->kill_step, "kill once the task reached this step")
      ->check(CLI::Range(1, 50));
  app.add_option("--continue-steps", o->continue_steps,
                 "kills the arm does not depend on: stop the task after this many steps (0 = to its end)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--poses", o->poses, "identification poses")->check(CLI::Range(4, 50));
  app.add_option("--arm-config", o->arm_config,
                 "extra ftwire-arm keys, YAML flow items (a broken variant: \"feedback_deadline: 0\")");
  app.add_flag("--no-gate", o->no_gate, "exit 0 whenever every case ran (targets not checked)");
  app.add_option(
         "--resume", o->resume,
         "to the next start: goto (a planned path when its straight way is unstable) or plan (always)")
      ->check(CLI::IsMember({"goto", "plan"}));
  return [o] { return FaultExperiment(*o).run(); };
});

}  // namespace ftwire::cli
