#include "system/system.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "ftwire/bridge/scene.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/handshake_watch.hpp"
#include "ftwire/dds/health.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::cli::system {
namespace {
using namespace std::chrono_literals;
namespace topics = dds::topics;
namespace S = wire_msgs::msg::TaskStatus_Constants;

volatile sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }
}  // namespace

void install_interrupt_handler() {
  signal(SIGINT, on_interrupt);
  signal(SIGTERM, on_interrupt);
}

bool interrupted() { return g_interrupted != 0; }

System::System(const std::string& dir, std::string client, std::uint64_t seed)
    : dir_(std::filesystem::absolute(dir).lexically_normal().string()),
      client_(std::move(client) + "-" + std::to_string(getpid())),
      seed_(seed) {
  std::filesystem::create_directories(dir_);
}

System::~System() { shutdown(); }

double System::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
}

void System::say(const std::string& s) const {
  std::printf("[%6.1fs] %s\n", elapsed(), s.c_str());
  std::fflush(stdout);
}

// The domain must be ours alone: services left on it by another run (a demo killed without
// cleanup, another user's demo with the same seed) would interleave their raw wrench, wire state
// and arm state with ours — the sensing spike test then flags almost every sample, and commands
// reach both worlds. A domain is free when no Health writer is discovered on it within 3 s.
void System::open_domain(int fixed_domain) {
  const bool fixed = fixed_domain >= 0;
  const int first = fixed ? fixed_domain : 180 + static_cast<int>(seed_ % 50);
  for (int attempt = 0; attempt < (fixed ? 1 : 50); ++attempt) {
    check();
    const int d = fixed ? first : 180 + (first - 180 + attempt) % 50;
    dds::ParticipantConfig pc;
    pc.domain_id = d;
    pc.name = client_;
    if (!security_dir_.empty()) pc.security = dds::security_from_dir(security_dir_, dds::kOperatorIdentity);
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
      domain_ = d;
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

void System::use_security(const std::string& pki_dir) {
  security_dir_ = std::filesystem::absolute(pki_dir).lexically_normal().string();
}

const sim::Wire& System::write_config(const SystemConfig& given) {
  SystemConfig config = given;
  config.security_dir = security_dir_;
  try {
    wire_ = sim::preset(config.preset);
  } catch (const std::exception& e) {
    throw Abort(e.what());
  }
  services_ = config.services;
  std::filesystem::remove(dir_ + "/identify-state.json");
  const std::string path = dir_ + "/ftwire.yaml";
  std::ofstream c(path);
  c << config_yaml(config, wire_, domain_, dir_);
  if (!c) throw Abort("cannot write " + path);
  return wire_;
}

void System::connect(std::function<void(const wire_msgs::msg::WireState&)> on_state) {
  if (!participant_) throw Abort("no DDS domain opened");
  using StateSub = dds::Subscriber<wire_msgs::msg::WireStatePubSubType>;
  StateSub::Callback cb;
  if (on_state)
    cb = [f = std::move(on_state)](const wire_msgs::msg::WireState& s, const dds::SampleMeta&) { f(s); };
  state_ = std::make_unique<StateSub>(participant_, topics::kWireState, dds::Role::kSensorStream, cb);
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
  events_ = std::make_unique<decltype(events_)::element_type>(
      participant_, topics::kEvents, dds::Role::kReliable,
      dds::Subscriber<wire_msgs::msg::EventPubSubType>::Callback{}, dds::QosOptions{}, 256);
  task_ = std::make_unique<decltype(task_)::element_type>(participant_, topics::kTaskRequest,
                                                          dds::Role::kCommand);
}

void System::start_children() {
  const std::string bin = process::executable_dir();
  std::filesystem::create_directories(dir_ + "/logs");
  for (const auto& name : services_) {
    std::string exe = bin;
    exe += "/";
    exe += name;
    if (!std::filesystem::exists(exe)) throw Abort("missing binary " + exe + " (build the project first)");
    children_.emplace_back(name, std::make_unique<process::ChildProcess>(
                                     std::vector<std::string>{exe, "--config", dir_ + "/ftwire.yaml"},
                                     std::vector<std::string>{}, dir_ + "/logs", name));
  }
  say("started " + std::to_string(children_.size()) + " services on DDS domain " + std::to_string(domain_) +
      (security_dir_.empty() ? "" : " with DDS Security") + " (logs in " + dir_ + "/logs)");
}

void System::check() {
  if (interrupted()) throw Abort("interrupted");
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

void System::sleep_checked(std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    check();
    std::this_thread::sleep_for(20ms);
  }
}

void System::wait_healthy(bool sensor_check, std::chrono::seconds timeout) {
  std::map<std::string, bool> ok;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (ok.size() < services_.size()) {
    check();
    if (std::chrono::steady_clock::now() > end)
      throw Abort("services did not report healthy within " + std::to_string(timeout.count()) + " s");
    for (const auto& h : health_->take_all()) {
      if (h.state() == 1 || h.state() == 2) ok[h.service()] = true;
    }
    std::this_thread::sleep_for(50ms);
  }
  say("all services healthy");
  if (!security_dir_.empty()) wait_authenticated(timeout);
  if (!sensor_check) return;
  // Sensor chain check against the truth (evaluation only): mean of the wire state over 0.5 s.
  sleep_checked(1000ms);
  geometry::Vec6 sum = geometry::Vec6::Zero();
  int n = 0;
  for (int k = 0; k < 25; ++k) {
    if (const auto s = state_->latest(); s && estimation::wire_flags::is_valid(s->flags())) {
      sum += dds::from_array(s->a());
      ++n;
    }
    sleep_checked(20ms);
  }
  if (const auto s = state_->latest(); s && !estimation::wire_flags::is_valid(s->flags())) {
    char b[64];
    std::snprintf(b, sizeof b, "sensor check: wire state flagged 0x%x", s->flags());
    say(b);
  }
  if (const auto tr = truth_->latest(); tr && n > 0) {
    const geometry::Vec6 a_meas = sum / n;
    const geometry::Vec6 a_true = dds::from_array(tr->a());
    char line[256];
    std::snprintf(line, sizeof line,
                  "sensor check: |a_meas - a_true| = %.4f (torque %.4f N·m, force %.4f N), |a_true| = %.3f",
                  (a_meas - a_true).norm(), (a_meas - a_true).head<3>().norm(),
                  (a_meas - a_true).tail<3>().norm(), a_true.norm());
    say(line);
    for (int i = 0; i < 6; ++i) std::printf("   a[%d] meas %+.4f true %+.4f\n", i, a_meas[i], a_true[i]);
  }
}

void System::wait_authenticated(std::chrono::seconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto end = t0 + timeout;
  dds::HandshakeWatch watch(services_, client_);
  int restarts = 0;
  while (true) {
    check();
    for (const auto& h : health_->take_all()) watch.add(h);
    if (watch.complete(Clock::now())) break;
    if (const auto stall = watch.stalled()) {
      std::string what = "DDS Security: the handshake of ";
      what += stall->reporter;
      what += " with ";
      what += stall->peer;
      if (restarts == 3) throw Abort(what + " stalled again");
      what += " stalled; restarting ";
      what += stall->restart;
      say(what);
      kill_child(stall->restart, SIGTERM);
      restart_child(stall->restart);
      ++restarts;
      watch.reset();
      end = Clock::now() + timeout;
    }
    if (Clock::now() > end) {
      throw Abort("DDS Security: services not all authenticated with each other within " +
                  std::to_string(timeout.count()) + " s");
    }
    std::this_thread::sleep_for(100ms);
  }
  char line[128];
  std::snprintf(line, sizeof line,
                "DDS Security: every service authenticated every other (%.1f s, %d restart(s))",
                std::chrono::duration<double>(Clock::now() - t0).count(), restarts);
  say(line);
}

Identified System::identify(const IdentifyOptions& o) {
  const auto t = std::chrono::steady_clock::now();
  for (int attempt = 1;; ++attempt) {
    excite(o, attempt, t);
    const auto p = params_->latest();
    if (attempt >= o.attempts || (p && p->converged())) break;
    // Another excitation from other poses; ftwire-identify keeps the samples it has (its
    // estimate is refit over all of them).
    say("identification did not converge: exciting again (attempt " + std::to_string(attempt + 1) + " of " +
        std::to_string(o.attempts) + ")");
  }
  // Freeze the estimate: the tasks that follow run on it, and their samples (taken at every rest)
  // must not change the model under a running task.
  if (o.hold) command("ftwire-identify", "hold");
  Identified r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  // The latched parameters are the result; the command's JSON says whether they converged.
  const auto p = params_->latest();
  if (!p) throw Abort("identification produced no parameters (logs: " + dir_ + "/logs/identify-excite.*)");
  r.params.c = {p->c()[0], p->c()[1], p->c()[2]};
  r.params.L = p->length();
  r.c = p->c();
  r.sigma_c = p->sigma_c();
  r.sigma_length = p->sigma_length();
  r.converged = p->converged();
  r.samples = p->samples();
  char line[256];
  std::snprintf(line, sizeof line,
                "identified c = (%.4f, %.4f, %.4f) N·m², L = %.4f m (%s, %u samples, %.1f s)", p->c()[0],
                p->c()[1], p->c()[2], p->length(), p->converged() ? "converged" : "not converged",
                p->samples(), r.seconds);
  say(line);
  return r;
}

void System::excite(const IdentifyOptions& o, int attempt, std::chrono::steady_clock::time_point t) {
  const std::string bin = process::executable_dir();
  char nominal[64];
  std::snprintf(nominal, sizeof nominal, "%.6g", o.nominal_c);
  std::vector<std::string> argv{bin + "/ftwire",
                                "identify",
                                "--excite",
                                "--domain",
                                std::to_string(domain_),
                                "--seed",
                                std::to_string(seed_ + 1000 * (attempt - 1)),
                                "--poses",
                                std::to_string(o.poses),
                                "--timeout",
                                std::to_string(static_cast<int>(o.timeout_s)),
                                "--nominal-c",
                                nominal,
                                nominal,
                                nominal,
                                "--nominal-length",
                                std::to_string(o.nominal_length),
                                "--max-translation",
                                std::to_string(o.max_translation),
                                "--max-rotation",
                                std::to_string(o.max_rotation)};
  if (!security_dir_.empty()) argv.insert(argv.end(), {"--secure", security_dir_});
  process::ChildProcess ex(argv, {}, dir_ + "/logs",
                           attempt == 1 ? "identify-excite" : "identify-excite-" + std::to_string(attempt));
  say("identification: exciting the wire (ftwire identify --excite)");
  while (!ex.wait(0ms)) {
    try {
      check();
    } catch (...) {
      ex.terminate();
      throw;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() > o.limit_s) {
      ex.terminate();
      throw Abort("identification did not finish within " + std::to_string(static_cast<int>(o.limit_s)) +
                  " s");
    }
    std::this_thread::sleep_for(50ms);
  }
}

std::optional<geometry::Vec6> System::valid_wire_state(int tries) {
  for (int k = 0; k < tries; ++k) {
    if (const auto s = state_->latest(); s && estimation::wire_flags::is_valid(s->flags()))
      return dds::from_array(s->a());
    sleep_checked(50ms);
  }
  return std::nullopt;
}

std::optional<geometry::Pose> System::arm_pose() {
  if (const auto a = arm_->latest()) return dds::from_msg(a->b());
  return std::nullopt;
}

void System::wait_for_arm(std::chrono::seconds timeout) {
  if (!task_->wait_for_readers(1, timeout)) throw Abort("ftwire-arm does not subscribe task requests");
  sleep_checked(500ms);  // let the arm's status writer match us too
}

TaskResult System::run_task(wire_msgs::msg::TaskRequest req, double timeout_s,
                            const std::function<void(const wire_msgs::msg::TaskStatus&)>& on_status) {
  return wait_task(send_task(std::move(req)), timeout_s, on_status);
}

std::uint64_t System::send_task(wire_msgs::msg::TaskRequest req) {
  req.request_id(next_id_++);
  req.client(client_);
  if (!task_->publish(req)) throw Abort("cannot publish the task request");
  return req.request_id();
}

TaskResult System::wait_task(std::uint64_t request_id, double timeout_s,
                             const std::function<void(const wire_msgs::msg::TaskStatus&)>& on_status,
                             const std::function<bool()>& poll) {
  TaskResult r;
  const auto t = std::chrono::steady_clock::now();
  while (true) {
    check();
    for (const auto& s : status_->take_all()) {
      if (s.client() != client_ || s.request_id() != request_id) continue;
      r.last = s;
      if (on_status) on_status(s);
    }
    if (r.last && r.last->state() >= S::SUCCEEDED) break;
    if (poll && poll()) {
      r.reason = "abandoned";
      break;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count() > timeout_s) {
      wire_msgs::msg::TaskRequest stop;
      stop.request_id(next_id_++);
      stop.client(client_);
      stop.kind(wire_msgs::msg::TaskRequest_Constants::STOP);
      task_->publish(stop);
      r.timed_out = true;
      r.reason = "timeout";
      break;
    }
    std::this_thread::sleep_for(poll ? 10ms : 20ms);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  if (r.last) {
    r.reached = r.last->state() == S::SUCCEEDED;
    r.steps = static_cast<int>(r.last->step());
    r.error = r.last->error();
    if (r.reason.empty()) r.reason = r.last->reason();
  }
  return r;
}

int System::kill_child(const std::string& name, int signo) {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i].first != name) continue;
    children_[i].second->signal(signo);
    const int rc = children_[i].second->terminate(5s);
    children_.erase(children_.begin() + static_cast<std::ptrdiff_t>(i));
    killed_[name] = i;
    return rc;
  }
  throw Abort("no running child " + name + " to kill");
}

void System::restart_child(const std::string& name) {
  const auto it = killed_.find(name);
  if (it == killed_.end()) throw Abort(name + " was not killed, cannot restart it");
  const std::string exe = process::executable_dir() + "/" + name;
  const int n = ++restarts_[name];
  auto child = std::make_unique<process::ChildProcess>(
      std::vector<std::string>{exe, "--config", dir_ + "/ftwire.yaml"}, std::vector<std::string>{},
      dir_ + "/logs", name + "-" + std::to_string(n));
  const std::size_t at = std::min(it->second, children_.size());
  children_.insert(children_.begin() + static_cast<std::ptrdiff_t>(at), {name, std::move(child)});
  killed_.erase(it);
}

void System::publish_scene(const collision::Scene& scene) {
  if (!scene_)
    scene_ =
        std::make_unique<decltype(scene_)::element_type>(participant_, topics::kScene, dds::Role::kLatched);
  if (!scene_->publish(bridge::to_msg(scene))) throw Abort("cannot publish the scene");
}

std::optional<wire_msgs::msg::PlanResult> System::plan(wire_msgs::msg::PlanRequest req, double timeout_s) {
  if (!planner_) {
    planner_ = std::make_unique<decltype(planner_)::element_type>(participant_, topics::kPlanRequest,
                                                                  topics::kPlanResult, client_ + "-plan");
    if (!planner_->wait_for_peer(20s))
      throw Abort("no ftwire-plan answered on DDS domain " + std::to_string(domain_));
    sleep_checked(500ms);
    planner_->set_resend_interval(1s);  // ftwire-plan answers a resend from its RequestLog
  }
  check();
  return planner_->call(std::move(req), std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)));
}

std::string System::command(const std::string& target, const std::string& verb, double timeout_s) {
  if (!commander_) {
    commander_ = std::make_unique<decltype(commander_)::element_type>(
        participant_, topics::kServiceCommand, topics::kServiceReply, client_ + "-cmd");
    if (!commander_->wait_for_peer(10s))
      throw Abort("no service answered commands on DDS domain " + std::to_string(domain_));
    // Several services read commands: the first match says nothing about the target's, and a
    // reply written before the target's reply writer matched us is lost. The services keep a
    // RequestLog, so a resend runs once and is answered again.
    commander_->set_resend_interval(500ms);
  }
  check();
  wire_msgs::msg::ServiceCommand c;
  c.header().stamp(dds::to_msg_time(dds::now_ns()));
  c.target(target);
  c.verb(verb);
  const auto r =
      commander_->call(c, std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000)),
                       [&](const wire_msgs::msg::ServiceReply& m) { return m.service() == target; });
  if (!r) throw Abort(target + " did not answer '" + verb + "' within " + std::to_string(timeout_s) + " s");
  if (!r->ok()) throw Abort(target + " refused '" + verb + "': " + r->message());
  return r->message();
}

std::string System::stop_children() {
  std::string failure;
  // Reverse start order: the arm first, the simulator last.
  for (std::size_t i = children_.size(); i-- > 0;) children_[i].second->signal(SIGTERM);
  for (std::size_t i = children_.size(); i-- > 0;) {
    const auto& [name, child] = children_[i];
    const int rc = child->terminate(10s);
    if (rc != 0 && failure.empty()) failure = name + " exited with code " + std::to_string(rc);
  }
  children_.clear();
  return failure;
}

std::string System::shutdown() {
  std::string failure = stop_children();
  planner_.reset();
  commander_.reset();
  scene_.reset();
  task_.reset();
  events_.reset();
  status_.reset();
  params_.reset();
  shape_.reset();
  truth_.reset();
  arm_.reset();
  state_.reset();
  health_.reset();
  participant_.reset();
  return failure;
}

}  // namespace ftwire::cli::system
