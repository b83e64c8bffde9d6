/// `ftwire demo`: the whole system on one machine. Starts ftwire-sim and every service on a
/// private DDS domain as child processes, identifies the wire from a short excitation, reaches a
/// sequence of goal shapes in closed loop, prints a summary table, writes summary.json and
/// report.html, and stops every child cleanly (also on Ctrl-C and when a child dies).
#include <signal.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "command_registry.hpp"
#include "demo/report.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/process/child_process.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::cli {
namespace {
using namespace std::chrono_literals;
using geometry::Pose;
using geometry::Vec6;
namespace topics = dds::topics;

volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

struct DemoOptions {
  std::string out = "out/demo";
  std::uint64_t seed = 1;
  bool quick = false;
  std::string preset = "nitinol-3mm-820";
  int domain = -1;
  int goals = 0;            ///< 0 = 2 (quick) or 4
  bool raw_sensor = false;  ///< keep the sensor's cross-talk and non-linearity (uncalibrated)
  /// Identification cost. `differential` (fit δa between rest poses) by default: the simulated
  /// wire has gravity, which the gravity-free model cannot explain; its wrench is nearly the same
  /// at nearby rest poses and largely cancels in the differences, while the absolute cost absorbs
  /// it into c1 (measured, Nitinol 3 mm: c1 off by 11…14 % absolute, by ≤ 3 % differential).
  std::string cost = "differential";
  /// Excitation: poses (0 = 10 quick, 14 full) within max_translation / max_rotation of the start
  /// pose. 6 poses in 0.06 m / 0.35 rad left c1 (torsion) poorly observed: σ_c1 ≈ 2.4 % and no
  /// convergence; 10 poses in 0.1 m / 0.6 rad converge in about 13 s with all four within 2 %.
  int poses = 0;
  double max_translation = 0.1;   ///< m
  double max_rotation = 0.6;      ///< rad
  bool round = false;             ///< identify with c2 = c3 (the wire's cross-section is round)
  std::vector<double> initial_b;  ///< start pose of the second gripper: x y z (m) roll pitch yaw (rad)
};

/// Thrown to end the demo early (interrupt, dead child, timeout); the message is the reason.
struct Abort : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Demo {
 public:
  explicit Demo(DemoOptions o) : opt_(std::move(o)) {}
  int run();

 private:
  void open_domain();
  void write_config();
  void start_children();
  void check();
  void sleep_checked(std::chrono::milliseconds d);
  void wait_healthy();
  void identify();
  void reach_goals();
  std::optional<Vec6> choose_goal(std::mt19937_64& rng, const Vec6& a_now, const Pose& b_now);
  void run_goal(int index, const Vec6& a_goal);
  void stop_children();
  double elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  void say(const std::string& s) const {
    std::printf("[%6.1fs] %s\n", elapsed(), s.c_str()), std::fflush(stdout);
  }

  DemoOptions opt_;
  demo::Record rec_;
  std::string dir_, cfg_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, std::unique_ptr<process::ChildProcess>>> children_;
  rod::WireParams identified_;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::HealthPubSubType>> health_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> state_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireTruthPubSubType>> truth_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>> shape_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>> params_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>> status_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::TaskRequestPubSubType>> task_;
  std::mutex mutex_;
  double last_wrench_t_ = -1.0;
  std::string client_ = "ftwire-demo-" + std::to_string(getpid());
};

const std::vector<std::string> kServices = {"ftwire-sim", "ftwire-sensing", "ftwire-shape", "ftwire-identify",
                                            "ftwire-arm"};

// The domain must be ours alone: services left on it by another run (a demo killed without
// cleanup, another user's demo with the same seed) would interleave their raw wrench, wire state
// and arm state with ours — the sensing spike test then flags almost every sample, and commands
// reach both worlds. A domain is free when no Health writer is discovered on it within 3 s.
void Demo::open_domain() {
  const bool fixed = opt_.domain >= 0;
  const int first = fixed ? opt_.domain : 180 + static_cast<int>(opt_.seed % 50);
  for (int attempt = 0; attempt < (fixed ? 1 : 50); ++attempt) {
    check();
    const int d = fixed ? first : 180 + (first - 180 + attempt) % 50;
    dds::ParticipantConfig pc;
    pc.domain_id = d;
    pc.name = client_;
    std::string error;
    participant_ = dds::Participant::create(pc, &error);
    if (!participant_) throw Abort("middleware error: " + error);
    health_ =
        std::make_unique<decltype(health_)::element_type>(participant_, topics::kHealth, dds::Role::kHealth);
    // Discovery takes up to a couple of seconds: busy as soon as a Health writer is matched or a
    // sample arrives.
    const auto t_probe = std::chrono::steady_clock::now();
    bool busy = false;
    while (!busy && std::chrono::steady_clock::now() - t_probe < 3s) {
      busy = health_->matched() > 0 || health_->received() > 0;
      if (!busy) std::this_thread::sleep_for(50ms);
    }
    if (!busy) {
      rec_.domain = d;
      return;
    }
    health_->wait_for_count(1, 1500ms);  // to name the service
    const auto heard = health_->take_all();
    const std::string who = heard.empty() ? std::string("a service") : heard.front().service();
    health_.reset();
    participant_.reset();
    if (fixed)
      throw Abort("DDS domain " + std::to_string(d) + " is in use (" + who +
                  " is running there, left by another run?); pick another --domain");
    say("DDS domain " + std::to_string(d) + " is in use (" + who + " is running there), trying the next");
  }
  throw Abort("no free DDS domain in 180..229");
}

void Demo::write_config() {
  sim::Wire w;
  try {
    w = sim::preset(opt_.preset);
  } catch (const std::exception& e) {
    throw Abort(e.what());
  }
  rec_.c_true = {w.c.x(), w.c.y(), w.c.z()};
  rec_.L_true = w.L;
  std::string initial_b;
  if (opt_.initial_b.size() == 6) {
    const auto& q = opt_.initial_b;
    std::ostringstream os;
    os << "    initial_b: {position: [" << q[0] << ", " << q[1] << ", " << q[2] << "], rpy: [" << q[3] << ", "
       << q[4] << ", " << q[5] << "]}\n";
    initial_b = os.str();
  }
  // ArmState goes out at truth_rate_hz; ftwire-shape's collision test reads its `moving` flag:
  // 50 Hz keeps that flag within 20 ms of the arm (at 20 Hz, up to 50 ms late).
  std::ofstream c(cfg_);
  c << "# Written by `ftwire demo`: every service on a private DDS domain.\n"
    << "dds: {domain_id: " << rec_.domain << "}\n"
    << "ftwire-sim:\n  mode: realtime\n  tick: 0.01\n  truth_rate_hz: 50\n"
    << "  world:\n    seed: " << opt_.seed << "\n    wire: {preset: " << opt_.preset << "}\n"
    << "    truth_points: 41\n"
    << initial_b
    // A calibrated sensor (as the control experiment of the thesis): what a calibration leaves
    // is noise, drift and spikes; cross-talk and the quadratic non-linearity are calibrated out.
    << (opt_.raw_sensor ? ""
                        : "    sensor: {cross_talk: [[1,0,0,0,0,0],[0,1,0,0,0,0],[0,0,1,0,0,0],[0,0,0,1,0,0],"
                          "[0,0,0,0,1,0],[0,0,0,0,0,1]], quadratic: [0, 0, 0, 0, 0, 0]}\n")
    << "    arm: {max_linear_speed: 0.15, max_angular_speed: 1.0, position_noise_std: 0.0,"
       " rotation_noise_std_deg: 0.0}\n"
    << "ftwire-sensing:\n  driver: sim\n  pipeline:\n"
    << "    frame: {preset: reference_hardware}\n"
    << "    gravity: {mass_kg: 0.35, cog_m: [0, 0, 0.06]}\n"
    // The sensor was tared before the wire was grasped (its bias at that time is known).
    << "    tare: {bias: [0.012, -0.008, 0.004, 0.35, -0.22, 0.6]}\n"
    << "    filter: {type: butterworth2, cutoff_hz: 20, rate_hz: 100}\n"
    << "ftwire-shape:\n  points: 41\n  nominal: {c: [" << w.c.x() << ", " << w.c.y() << ", " << w.c.z()
    << "], length: " << w.L << "}\n"
    << "ftwire-identify:\n  state_file: " << dir_ << "/identify-state.json\n"
    << "  estimator: {cost: " << opt_.cost
    << (opt_.round ? ", round: true}\n" : "}\n")
    // The stop rule must sit above the noise of the averaged wire state: with the sensor's
    // 0.05 N force noise (≈ 0.12 normalised units per axis for this wire) a 5-sample mean
    // scatters by ~0.05–0.15, so ε = 0.02 was reached only by a lucky dip (a goal ran out of its
    // 200 steps hovering at 0.04–0.16). 10 samples and ε = 0.05 (≈ 5 mm of shape here; the demo
    // passes at 30 mm).
    << "ftwire-arm: {samples: 10, tolerance: 0.05}\n";
  if (!c) throw Abort("cannot write " + cfg_);
}

void Demo::start_children() {
  const std::string bin = process::executable_dir();
  std::filesystem::create_directories(dir_ + "/logs");
  for (const auto& name : kServices) {
    std::string exe = bin;
    exe += "/";
    exe += name;
    if (!std::filesystem::exists(exe)) throw Abort("missing binary " + exe + " (build the project first)");
    children_.emplace_back(
        name, std::make_unique<process::ChildProcess>(std::vector<std::string>{exe, "--config", cfg_},
                                                      std::vector<std::string>{}, dir_ + "/logs", name));
  }
  say("started " + std::to_string(children_.size()) + " services on DDS domain " +
      std::to_string(rec_.domain) + " (logs in " + dir_ + "/logs)");
}

void Demo::check() {
  if (g_interrupted != 0) throw Abort("interrupted");
  for (auto& [name, child] : children_) {
    if (auto rc = child->wait(0ms)) {
      std::string err = child->stderr_text();
      while (!err.empty() && err.back() == '\n') err.pop_back();
      const auto nl = err.rfind('\n');
      throw Abort(name + " exited with code " + std::to_string(*rc) + ": " +
                  (nl == std::string::npos ? err : err.substr(nl + 1)));
    }
  }
}

void Demo::sleep_checked(std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    check();
    std::this_thread::sleep_for(20ms);
  }
}

void Demo::wait_healthy() {
  std::map<std::string, bool> ok;
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (ok.size() < kServices.size()) {
    check();
    if (std::chrono::steady_clock::now() > end) throw Abort("services did not report healthy within 60 s");
    for (const auto& h : health_->take_all()) {
      if (h.state() == 1 || h.state() == 2) ok[h.service()] = true;
    }
    std::this_thread::sleep_for(50ms);
  }
  say("all services healthy");
  // Sensor chain check against the truth (evaluation only): mean of the wire state over 0.5 s.
  sleep_checked(1000ms);
  Vec6 sum = Vec6::Zero();
  int n = 0;
  for (int k = 0; k < 25; ++k) {
    if (const auto s = state_->latest(); s && estimation::wire_flags::is_valid(s->flags())) {
      sum += dds::from_array(s->a());
      ++n;
    }
    sleep_checked(20ms);
  }
  if (const auto s = state_->latest(); s && !estimation::wire_flags::is_valid(s->flags())) {
    say("sensor check: wire state flagged 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%x", s->flags());
      return std::string(b);
    }());
  }
  if (const auto tr = truth_->latest(); tr && n > 0) {
    const Vec6 a_meas = sum / n;
    const Vec6 a_true = dds::from_array(tr->a());
    char line[256];
    std::snprintf(line, sizeof line,
                  "sensor check: |a_meas - a_true| = %.4f (torque %.4f N·m, force %.4f N), |a_true| = %.3f",
                  (a_meas - a_true).norm(), (a_meas - a_true).head<3>().norm(),
                  (a_meas - a_true).tail<3>().norm(), a_true.norm());
    say(line);
    for (int i = 0; i < 6; ++i) std::printf("   a[%d] meas %+.4f true %+.4f\n", i, a_meas[i], a_true[i]);
  }
}

void Demo::identify() {
  const auto t = std::chrono::steady_clock::now();
  const std::string bin = process::executable_dir();
  char nominal[128];
  // The excitation's stability check uses nominal parameters 10 % off the truth: the demo does
  // not know the wire.
  std::snprintf(nominal, sizeof nominal, "%.6g", rec_.c_true[1] * 1.1);
  const std::string poses = std::to_string(opt_.poses > 0 ? opt_.poses : (opt_.quick ? 10 : 14));
  // After the last pose no new sample comes: a longer wait only delays the demo (the latched
  // estimate is used either way).
  const std::string timeout = opt_.quick ? "10" : "20";
  process::ChildProcess ex({bin + "/ftwire",
                            "identify",
                            "--excite",
                            "--domain",
                            std::to_string(rec_.domain),
                            "--seed",
                            std::to_string(opt_.seed),
                            "--poses",
                            poses,
                            "--timeout",
                            timeout,
                            "--nominal-c",
                            nominal,
                            nominal,
                            nominal,
                            "--nominal-length",
                            std::to_string(rec_.L_true * 1.05),
                            "--max-translation",
                            std::to_string(opt_.max_translation),
                            "--max-rotation",
                            std::to_string(opt_.max_rotation)},
                           {}, dir_ + "/logs", "identify-excite");
  say("identification: exciting the wire (ftwire identify --excite)");
  while (!ex.wait(0ms)) {
    try {
      check();
    } catch (...) {
      ex.terminate();
      throw;
    }
    if (std::chrono::steady_clock::now() - t > 180s) {
      ex.terminate();
      throw Abort("identification did not finish within 180 s");
    }
    std::this_thread::sleep_for(50ms);
  }
  rec_.identify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  // The latched parameters are the result; the command's JSON says whether they converged.
  const auto p = params_->latest();
  if (!p) throw Abort("identification produced no parameters: " + ex.stdout_text() + ex.stderr_text());
  identified_.c = {p->c()[0], p->c()[1], p->c()[2]};
  identified_.L = p->length();
  rec_.c_identified = p->c();
  rec_.sigma_c = p->sigma_c();
  rec_.L_identified = p->length();
  rec_.sigma_L = p->sigma_length();
  rec_.converged = p->converged();
  rec_.identified = true;
  char line[256];
  std::snprintf(line, sizeof line,
                "identified c = (%.4f, %.4f, %.4f) N·m², L = %.4f m (%s, %u samples, %.1f s)", p->c()[0],
                p->c()[1], p->c()[2], p->length(), p->converged() ? "converged" : "not converged",
                p->samples(), rec_.identify_seconds);
  say(line);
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

namespace {
double rms_mm(const std::vector<demo::Point3>& a, const std::vector<demo::Point3>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  if (n == 0) return std::nan("");
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s += std::pow(a[i].x - b[i].x, 2) + std::pow(a[i].y - b[i].y, 2) + std::pow(a[i].z - b[i].z, 2);
  }
  return 1000.0 * std::sqrt(s / static_cast<double>(n));
}
template <class Seq>
std::vector<demo::Point3> to_points(const Seq& seq) {
  std::vector<demo::Point3> out;
  out.reserve(seq.size());
  for (const auto& p : seq) out.push_back({p.x(), p.y(), p.z()});
  return out;
}
}  // namespace

void Demo::run_goal(int index, const Vec6& a_goal) {
  demo::GoalRecord g;
  g.a_goal = dds::to_array(a_goal);
  const auto t = std::chrono::steady_clock::now();
  wire_msgs::msg::TaskRequest req;
  req.request_id(static_cast<unsigned long long>(index + 1));
  req.client(client_);
  req.kind(wire_msgs::msg::TaskRequest_Constants::GOTO);
  req.goal_wrench(dds::to_array(a_goal));
  if (!task_->publish(req)) throw Abort("cannot publish the task request");
  const double timeout_s = opt_.quick ? 60.0 : 120.0;
  std::optional<wire_msgs::msg::TaskStatus> last;
  int printed_step = -1;
  while (true) {
    check();
    for (const auto& s : status_->take_all()) {
      if (s.client() != client_ || s.request_id() != req.request_id()) continue;
      last = s;
      std::lock_guard lock(mutex_);
      rec_.errors.push_back({elapsed(), s.error(), index});
    }
    if (last && static_cast<int>(last->step()) >= printed_step + 10) {
      printed_step = static_cast<int>(last->step());
      char line[160];
      std::snprintf(line, sizeof line, "goal %d: step %u, error %.3f", index + 1, last->step(),
                    last->error());
      say(line);
    }
    if (last && last->state() >= wire_msgs::msg::TaskStatus_Constants::SUCCEEDED) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() > timeout_s) {
      wire_msgs::msg::TaskRequest stop;
      stop.request_id(1000 + static_cast<unsigned long long>(index));
      stop.client(client_);
      stop.kind(wire_msgs::msg::TaskRequest_Constants::STOP);
      task_->publish(stop);
      g.reason = "timeout";
      break;
    }
    std::this_thread::sleep_for(20ms);
  }
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  if (last) {
    g.reached = last->state() == wire_msgs::msg::TaskStatus_Constants::SUCCEEDED;
    g.steps = static_cast<int>(last->step());
    g.final_error = last->error();
    if (g.reason.empty()) g.reason = last->reason();
  }
  sleep_checked(600ms);  // fresh truth and shape after the last step
  if (const auto tr = truth_->latest()) g.true_shape = to_points(tr->points());
  if (const auto sh = shape_->latest()) g.estimated_shape = to_points(sh->points());
  rod::ForwardOptions fo;
  fo.points = static_cast<int>(std::max<std::size_t>(2, g.true_shape.size()));
  fo.jacobian = false;
  fo.stability = false;
  const auto f = rod::forward(identified_, a_goal, fo);
  for (const auto& p : f.points) g.goal_shape.push_back({p.x(), p.y(), p.z()});
  g.shape_error_mm = rms_mm(g.true_shape, g.goal_shape);
  g.estimate_error_mm = rms_mm(g.true_shape, g.estimated_shape);
  char line[256];
  std::snprintf(line, sizeof line, "goal %d: %s in %d steps (%.1f s), error %.3f, shape error %.1f mm%s%s",
                index + 1, g.reached ? "reached" : "NOT reached", g.steps, g.seconds, g.final_error,
                g.shape_error_mm, g.reason.empty() ? "" : ", ", g.reason.c_str());
  say(line);
  rec_.goals.push_back(g);
}

void Demo::reach_goals() {
  if (!task_->wait_for_readers(1, 20s)) throw Abort("ftwire-arm does not subscribe task requests");
  sleep_checked(500ms);  // let the arm's status writer match us too
  std::mt19937_64 rng(opt_.seed * 7919 + 17);
  const int n = opt_.goals > 0 ? opt_.goals : (opt_.quick ? 2 : 4);
  for (int i = 0; i < n; ++i) {
    check();
    std::optional<Vec6> a_now;
    for (int k = 0; k < 100 && !a_now; ++k) {
      if (const auto s = state_->latest(); s && estimation::wire_flags::is_valid(s->flags())) {
        a_now = dds::from_array(s->a());
      } else {
        sleep_checked(50ms);
      }
    }
    const auto arm = arm_->latest();
    if (!a_now || !arm) throw Abort("no valid wire state or arm state");
    const auto goal = choose_goal(rng, *a_now, dds::from_msg(arm->b()));
    if (!goal) throw Abort("no stable goal found near the current configuration");
    run_goal(i, *goal);
  }
}

void Demo::stop_children() {
  // Reverse start order: the arm first, the simulator last.
  for (std::size_t i = children_.size(); i-- > 0;) children_[i].second->signal(SIGTERM);
  for (std::size_t i = children_.size(); i-- > 0;) {
    const auto& [name, child] = children_[i];
    const int rc = child->terminate(10s);
    if (rc != 0 && rec_.failure.empty()) rec_.failure = name + " exited with code " + std::to_string(rc);
  }
  children_.clear();
}

int Demo::run() {
  signal(SIGINT, on_interrupt);
  signal(SIGTERM, on_interrupt);
  dir_ = std::filesystem::absolute(opt_.out).lexically_normal().string();
  std::filesystem::create_directories(dir_);
  std::filesystem::remove(dir_ + "/identify-state.json");
  cfg_ = dir_ + "/ftwire.yaml";
  rec_.seed = opt_.seed;
  rec_.quick = opt_.quick;
  rec_.preset = opt_.preset;
  rec_.domain = opt_.domain >= 0 ? opt_.domain : 180 + static_cast<int>(opt_.seed % 50);
  rec_.shape_threshold_mm = 30.0;
  rec_.param_threshold = 0.10;
  try {
    open_domain();
    write_config();
    state_ = std::make_unique<decltype(state_)::element_type>(
        participant_, topics::kWireState, dds::Role::kSensorStream,
        [this](const wire_msgs::msg::WireState& s, const dds::SampleMeta&) {
          const double t = elapsed();
          std::lock_guard lock(mutex_);
          if (t - last_wrench_t_ < 0.05 || !estimation::wire_flags::is_valid(s.flags())) return;
          last_wrench_t_ = t;
          rec_.wrench.push_back({t, s.a()});
        });
    arm_ = std::make_unique<decltype(arm_)::element_type>(
        participant_, topics::kArmState, dds::Role::kSensorStream,
        dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>::Callback{});
    truth_ = std::make_unique<decltype(truth_)::element_type>(
        participant_, topics::kTruth, dds::Role::kSensorStream,
        dds::Subscriber<wire_msgs::msg::WireTruthPubSubType>::Callback{}, dds::QosOptions{}, 4);
    shape_ = std::make_unique<decltype(shape_)::element_type>(
        participant_, topics::kShape, dds::Role::kSensorStream,
        dds::Subscriber<wire_msgs::msg::WireShapePubSubType>::Callback{}, dds::QosOptions{}, 4);
    params_ =
        std::make_unique<decltype(params_)::element_type>(participant_, topics::kParams, dds::Role::kLatched);
    status_ = std::make_unique<decltype(status_)::element_type>(participant_, topics::kTaskStatus,
                                                                dds::Role::kReliable);
    task_ = std::make_unique<decltype(task_)::element_type>(participant_, topics::kTaskRequest,
                                                            dds::Role::kCommand);
    start_children();
    wait_healthy();
    identify();
    reach_goals();
    rec_.failure.clear();
  } catch (const Abort& e) {
    rec_.failure = e.what();
    say(std::string("stopping: ") + e.what());
  } catch (const std::exception& e) {
    rec_.failure = e.what();
    say(std::string("stopping: ") + e.what());
  }
  stop_children();
  // Release DDS before judging, so a late callback cannot touch the record.
  status_.reset();
  state_.reset();
  participant_.reset();

  // Pass rule: identification within param_threshold on every parameter, every goal reached
  // with a shape error under shape_threshold_mm, and every child stopped cleanly.
  std::string why = rec_.failure;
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
  }
  rec_.failure = why;
  rec_.passed = why.empty();
  rec_.seconds = elapsed();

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
  if (!demo::write_outputs(rec_, dir_, &error)) std::fprintf(stderr, "ftwire demo: %s\n", error.c_str());
  std::printf("\n%s in %.1f s%s%s — %s/summary.json, %s/report.html\n", rec_.passed ? "PASSED" : "FAILED",
              rec_.seconds, rec_.passed ? "" : ": ", rec_.failure.c_str(), dir_.c_str(), dir_.c_str());
  if (g_interrupted != 0) return 130;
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
  return [o] { return Demo(*o).run(); };
});

}  // namespace
}  // namespace ftwire::cli
