#include "arm_service.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::arm {
namespace {
namespace C = wire_msgs::msg::TaskRequest_Constants;
namespace S = wire_msgs::msg::TaskStatus_Constants;
namespace E = wire_msgs::msg::Event_Constants;
using control::StopReason;
using control::Verdict;

/// Monotonic clock, ns: the time base of the feedback gate (not a message stamp).
std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

control::Vec6 vec6(const std::array<double, 6>& a) { return dds::from_array(a); }

/// TaskRequest → TaskSpec. 0 in gain / tolerance / max_steps means the configured default; any
/// other value (also a negative or NaN one) is an override and is validated as such.
std::optional<control::TaskSpec> to_spec(const wire_msgs::msg::TaskRequest& r, std::string* error) {
  control::TaskSpec t;
  switch (r.kind()) {
    case C::GOTO:
      t.mode = control::Mode::kGoal;
      break;
    case C::TRACK:
      t.mode = control::Mode::kTrack;
      break;
    case C::OPEN_LOOP:
      t.mode = control::Mode::kOpenLoop;
      break;
    case C::EXCITE:
      *error = "EXCITE is not served by ftwire-arm";
      return std::nullopt;
    default:
      *error = "unknown task kind " + std::to_string(r.kind());
      return std::nullopt;
  }
  t.goal = vec6(r.goal_wrench());
  for (const auto& w : r.path()) t.path.push_back(vec6(w.a()));
  if (r.gain() != 0.0) t.overrides.gain = r.gain();
  if (r.tolerance() != 0.0) t.overrides.tolerance = r.tolerance();
  if (r.max_steps() != 0)
    t.overrides.max_steps = static_cast<int>(std::min<std::uint32_t>(r.max_steps(), 1000000));
  return t;
}
}  // namespace

std::string ArmService::describe() const {
  const bool poses = cfg_.driver.type == "pose_stamped";
  const std::string arm_in = poses ? cfg_.driver.base_pose_topic + ", " + cfg_.driver.second_pose_topic +
                                         " (geometry_msgs/PoseStamped)"
                                   : std::string(dds::topics::kArmState);
  const std::string arm_out = poses ? cfg_.driver.target_topic + " (geometry_msgs/PoseStamped)"
                                    : std::string(dds::topics::kGripperCommand);
  return "closed-loop wire control; consumes " + std::string(dds::topics::kTaskRequest) + ", " +
         std::string(dds::topics::kWireState) + ", " + arm_in + ", " + std::string(dds::topics::kParams) +
         ", " + std::string(dds::topics::kEvents) + "; produces " + arm_out + ", " +
         std::string(dds::topics::kTaskStatus);
}

void ArmService::start(service::Context& ctx) {
  ctx_ = &ctx;
  params_ = cfg_.wire;
  gate_ = control::FeedbackGate(cfg_.controller.samples, cfg_.stale_timeout_s);
  // Unique per process start, so an arm that remembers an earlier controller's ids never
  // appears to have settled on one of ours.
  next_command_id_ = static_cast<std::uint64_t>(dds::now_ns() / 1000);
  auto p = ctx.participant;
  status_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::TaskStatusPubSubType>>(
      p, dds::topics::kTaskStatus, dds::Role::kReliable);
  auto on_state = [this](const control::DriverState& s) { on_arm_state(s); };
  if (cfg_.driver.type == "pose_stamped") {
    driver_ = std::make_unique<PoseStampedArmDriver>(p, cfg_.driver, on_state);
  } else {
    driver_ = std::make_unique<DdsArmDriver>(p, cfg_.linear_speed, cfg_.angular_speed, cfg_.command_timeout_s,
                                             on_state);
  }
  wire_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>>(
      p, dds::topics::kWireState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::WireState& m, const dds::SampleMeta&) { on_wire_state(m); });
  params_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>>(
      p, dds::topics::kParams, dds::Role::kLatched,
      [this](const wire_msgs::msg::WireParams& m, const dds::SampleMeta&) { on_params(m); });
  event_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::EventPubSubType>>(
      p, dds::topics::kEvents, dds::Role::kReliable,
      [this](const wire_msgs::msg::Event& m, const dds::SampleMeta&) { on_event(m); });
  worker_ = std::thread([this] { worker(); });
  request_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::TaskRequestPubSubType>>(
      p, dds::topics::kTaskRequest, dds::Role::kCommand,
      [this](const Request& r, const dds::SampleMeta&) { on_request(r); });
  const auto& k = cfg_.controller;
  spdlog::info(
      "ftwire-arm: K = {}, eps = {}, n = {}, step <= {} m / {} rad, budget {} steps, stale after {} s "
      "({} s while moving), command refresh {} s / timeout {} s",
      k.gain, k.tolerance, k.samples, k.limits.max_translation, k.limits.max_rotation, k.max_steps,
      cfg_.stale_timeout_s, cfg_.feedback_deadline_s, cfg_.command_refresh_s, cfg_.command_timeout_s);
}

bool ArmService::tick(service::Context& /*ctx*/) { return true; }

void ArmService::stop() {
  request_sub_.reset();  // no new requests
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
  event_sub_.reset();
  params_sub_.reset();
  wire_sub_.reset();
  driver_.reset();
  status_pub_.reset();
}

// ------------------------------------------------------------------ callbacks (DDS threads)

void ArmService::on_request(const Request& r) {
  std::optional<Request> superseded;
  {
    std::lock_guard lock(mutex_);
    if (r.kind() == C::STOP) {
      stop_request_ = r;
      superseded = std::move(pending_);
      pending_.reset();
    } else {
      superseded = std::move(pending_);
      pending_ = r;
    }
  }
  cv_.notify_all();
  if (superseded) {
    status(*superseded, S::STOPPED, 0.0, NAN, 0, 0,
           r.kind() == C::STOP ? "stop: cancelled by a stop request before it started"
                               : "preempted: a newer request arrived before it started");
  }
}

void ArmService::on_wire_state(const wire_msgs::msg::WireState& m) {
  if (ctx_ != nullptr) ctx_->health->count_in();
  const control::Vec6 a = vec6(m.a());
  const bool valid = estimation::wire_flags::is_valid(m.flags()) && a.allFinite();
  {
    std::lock_guard lock(mutex_);
    wire_heard_ = true;
    gate_.wire_state(a, valid, steady_ns());
  }
  cv_.notify_all();
}

void ArmService::on_arm_state(const control::DriverState& m) {
  {
    std::lock_guard lock(mutex_);
    const std::int64_t now = steady_ns();
    last_arm_ns_ = now;
    gate_.arm_state(m.moving, m.last_command_id, now);
    // A refused command (out of reach, outside the arm's workspace) ends the task: the controller
    // must not go on integrating commands that the arm does not execute.
    const std::uint64_t last_sent = last_sent_id_.load();
    if (task_active_ && !event_ && last_sent != 0 && m.last_command_id == last_sent &&
        last_sent >= task_first_command_id_ && m.status.rfind("refused", 0) == 0) {
      event_ = Verdict{StopReason::kDriver,
                       "the arm " + m.status + " (command " + std::to_string(m.last_command_id) + ")"};
    }
  }
  cv_.notify_all();
}

void ArmService::on_params(const wire_msgs::msg::WireParams& m) {
  rod::WireParams p = cfg_.wire;
  p.c = control::Vec3(m.c()[0], m.c()[1], m.c()[2]);
  p.L = m.length();
  if (auto e = p.validate()) {
    spdlog::warn("ftwire-arm: ignoring invalid WireParams ({}): {}", m.method(), *e);
    return;
  }
  if (cfg_.require_converged_params && !m.converged()) {
    spdlog::info("ftwire-arm: WireParams not converged ({}), model kept", m.method());
    return;
  }
  std::lock_guard lock(mutex_);
  params_ = p;
  spdlog::info("ftwire-arm: model parameters c = ({}, {}, {}) N m^2, L = {} m ({}); used from the next task",
               p.c(0), p.c(1), p.c(2), p.L, m.method());
}

void ArmService::on_event(const wire_msgs::msg::Event& m) {
  if (m.kind() != E::COLLISION && m.kind() != E::SNAP) return;
  const StopReason why = m.kind() == E::COLLISION ? StopReason::kCollision : StopReason::kSnap;
  {
    std::lock_guard lock(mutex_);
    if (!task_active_) {
      spdlog::warn("ftwire-arm: {} event from {} while idle: {}", control::to_string(why), m.source(),
                   m.text());
      return;
    }
    if (!event_) event_ = Verdict{why, m.text() + " (from " + m.source() + ")"};
  }
  cv_.notify_all();
}

// ------------------------------------------------------------------ worker

void ArmService::worker() {
  while (true) {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return quit_ || pending_ || stop_request_; });
    if (quit_) return;
    if (stop_request_) {  // a STOP while idle: hold where the arm is
      lock.unlock();
      hold();
      reply_stop_request("halted");
      continue;
    }
    Request r = *pending_;
    pending_.reset();
    lock.unlock();
    try {
      run_task(r);
    } catch (const std::exception& e) {
      spdlog::error("ftwire-arm: task {} failed: {}", r.request_id(), e.what());
      hold();
      status(r, S::FAILED, 0.0, NAN, 0, 0, std::string("internal error: ") + e.what());
      std::lock_guard relock(mutex_);
      task_active_ = false;
    }
  }
}

ArmService::Feedback ArmService::wait_feedback(std::unique_lock<std::mutex>& lock, const Request& r) {
  (void)r;
  const std::int64_t t0 = steady_ns();
  const auto settle_ns = static_cast<std::int64_t>(cfg_.settle_timeout_s * 1e9);
  const auto start_ns = static_cast<std::int64_t>(cfg_.start_timeout_s * 1e9);
  const auto deadline_ns = static_cast<std::int64_t>(cfg_.feedback_deadline_s * 1e9);
  const auto refresh_ns = static_cast<std::int64_t>(cfg_.command_refresh_s * 1e9);
  std::int64_t refreshed_ns = t0;
  std::string held_on_gap;  ///< why this step's motion was held on a feedback gap (empty: it was not)
  while (true) {
    const std::int64_t now = steady_ns();
    // A command executes: keep the arm's watchdog fed, and never let it move on dead feedback —
    // valid wire states must keep coming while the arm still reports its state (a stalled
    // simulator stalls both streams and moves nothing; the stale rule below covers that).
    const bool executing = gate_.waiting_ns(now) > 0;
    if (executing && cfg_.command_timeout_s > 0.0 && now - refreshed_ns >= refresh_ns) {
      refreshed_ns = now;
      lock.unlock();
      driver_->refresh();
      lock.lock();
      continue;
    }
    if (executing && held_on_gap.empty() && deadline_ns > 0 && last_arm_ns_ &&
        now - *last_arm_ns_ <= deadline_ns && now - gate_.monitor().last_ns() > deadline_ns) {
      // The arm never moves on dead feedback: hold at once. A gap that closes within
      // stale_timeout (a loaded machine, a lost burst) costs a pause, not the task: the step's
      // feedback is then taken where the arm stopped. One that does not ends the task (below).
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "held after no valid wire state for %.3f s while the arm moved (deadline %.3f s)",
                    gate_.monitor().age_s(now), cfg_.feedback_deadline_s);
      held_on_gap = buf;
      spdlog::warn("ftwire-arm: {}; resuming if valid wire states return within {:.2f} s", held_on_gap,
                   cfg_.stale_timeout_s);
      lock.unlock();
      const auto hold_id = hold();
      lock.lock();
      if (hold_id) gate_.command_sent(*hold_id, steady_ns());  // the feedback is taken on the hold
      continue;
    }
    if (quit_) return Verdict{StopReason::kStopRequest, "ftwire-arm is shutting down"};
    if (stop_request_) return Verdict{StopReason::kStopRequest, "requested by " + stop_request_->client()};
    if (pending_) {
      return Verdict{StopReason::kPreempted, "replaced by request " + std::to_string(pending_->request_id()) +
                                                 " of " + pending_->client()};
    }
    if (event_) return *event_;
    if (auto f = gate_.feedback()) return *f;
    // A freshly started arm (its WireState reader not matched yet) waits for the stream like it
    // waits for ArmState; nothing moves before the first feedback.
    if (!wire_heard_ && gate_.stale(now) && now - t0 > start_ns) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "no wire state received within %.2f s of the request (start_timeout)",
                    cfg_.start_timeout_s);
      return Verdict{StopReason::kStale, buf};
    }
    if (wire_heard_ && gate_.stale(now)) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "no valid wire state for %.2f s (timeout %.2f s)",
                    gate_.monitor().age_s(now), cfg_.stale_timeout_s);
      return Verdict{StopReason::kStale, held_on_gap.empty() ? std::string(buf) : held_on_gap + "; " + buf};
    }
    if (!last_arm_ns_ && now - t0 > start_ns) {
      return Verdict{StopReason::kDriver, "no arm state (ArmState or measured poses) received within " +
                                              std::to_string(cfg_.start_timeout_s) + " s"};
    }
    if (!gate_.settled() && now - t0 > settle_ns) {
      return Verdict{StopReason::kDriver, "the arm did not settle on the command within " +
                                              std::to_string(cfg_.settle_timeout_s) + " s"};
    }
    cv_.wait_for(lock, std::chrono::milliseconds(5));
  }
}

void ArmService::run_task(const Request& r) {
  std::string error;
  const auto spec = to_spec(r, &error);
  if (!spec) {
    status(r, S::REJECTED, 0.0, NAN, 0, 0, "bad input: " + error);
    return;
  }
  if (auto e = control::validate(*spec, cfg_.controller)) {
    status(r, S::REJECTED, 0.0, NAN, 0, 0, "bad input: " + *e);
    return;
  }
  status(r, S::ACCEPTED, 0.0, NAN, 0, 0, "");
  rod::WireParams model;
  Feedback fb;
  Rest rest;
  {
    std::unique_lock lock(mutex_);
    model = params_;
    gate_ = control::FeedbackGate(averaging(control::apply(cfg_.controller, spec->overrides), model),
                                  cfg_.stale_timeout_s);
    const std::int64_t now = steady_ns();
    gate_.begin(now);
    const std::uint64_t last_sent = last_sent_id_.load();
    if (last_sent != 0) gate_.command_sent(last_sent, now);  // settle on our last command first
    event_.reset();
    task_first_command_id_ = last_sent != 0 ? last_sent + 1 : 0;  // a refusal before the task is not its own
    task_active_ = true;
    fb = wait_feedback(lock, r);
    if (std::holds_alternative<control::Vec6>(fb)) rest = {gate_.feedback_covariance(), gate_.samples()};
  }
  // The loaded model sees the weight in the base wire frame: g from the base gripper's world
  // orientation, fixed for the task (the base gripper does not move during one).
  control::ControllerConfig controller = cfg_.controller;
  std::string loading_error;
  if (cfg_.line_density_kg_m > 0.0) {
    const auto st = driver_->state();
    if (st && st->base_R_world) {
      controller.loading.line_density_kg_m = cfg_.line_density_kg_m;
      controller.loading.gravity_base = st->base_R_world->transpose() * cfg_.gravity_world;
    } else {
      loading_error = "model 'loaded' needs the base gripper's orientation (ArmState.base_world)";
    }
  }
  control::TaskController ctl(model, controller);
  double error_now = NAN;
  int step = 0;
  int waypoint = 0;
  double progress = 0.0;
  auto end = [&](std::uint8_t state, const std::string& reason, bool do_hold) {
    if (do_hold) hold();
    status(r, state, progress, error_now, step, waypoint, reason);
    spdlog::info("ftwire-arm: task {} of {} ended after {} steps: {} {}", r.request_id(), r.client(), step,
                 state == S::SUCCEEDED ? "succeeded" : "not succeeded", reason);
    std::lock_guard lock(mutex_);
    task_active_ = false;
  };
  auto end_on = [&](const Verdict& v) {
    const bool stop_req = v.reason == StopReason::kStopRequest;
    const std::uint8_t state = v.reason == StopReason::kDriver ? S::FAILED : S::STOPPED;
    end(state, v.text(), v.reason != StopReason::kPreempted);
    if (stop_req) reply_stop_request("halted");
  };
  if (auto* v = std::get_if<Verdict>(&fb)) {
    end_on(*v);
    return;
  }
  if (!loading_error.empty()) {
    end(S::REJECTED, "bad input: " + loading_error, false);
    return;
  }
  control::Pose b = driver_->state()->b;
  control::Feedback fused =
      feedback(model, controller.loading, std::get<control::Vec6>(fb), rest, b, std::nullopt);
  control::Vec6 a = fused.a;
  if (auto e = ctl.start(*spec, b, a)) {
    error_now = rod::distance(model, spec->final_goal(), a);
    end(S::REJECTED, "bad input: " + *e, false);
    return;
  }
  spdlog::info("ftwire-arm: task {} of {} ({}): error {:.4f}", r.request_id(), r.client(),
               control::to_string(spec->mode), rod::distance(model, spec->final_goal(), a));
  while (true) {
    const control::Decision d = ctl.update(b, a, fused.covariance);
    error_now = d.error;
    waypoint = d.waypoint;
    progress = d.progress;
    step = d.step;
    if (d.action == control::Action::kSucceeded) {
      end(S::SUCCEEDED, d.detail, false);
      return;
    }
    if (d.terminal()) {
      end(d.action == control::Action::kStopped ? S::STOPPED : S::FAILED, d.reason_text(), true);
      return;
    }
    status(r, S::RUNNING, d.progress, d.error, d.step, d.waypoint, "");
    const bool move = d.action == control::Action::kMove;  // else kMeasure: hold, average longer
    const std::uint64_t id = move ? send(d.target) : 0;
    {
      std::unique_lock lock(mutex_);
      control::ControllerConfig next = ctl.config();
      next.samples = d.samples > 0 ? d.samples : next.samples;
      gate_.set_rule(averaging(next, model));
      if (move) {
        gate_.command_sent(id, steady_ns());
      } else {
        gate_.remeasure();
      }
      fb = wait_feedback(lock, r);
      if (std::holds_alternative<control::Vec6>(fb)) rest = {gate_.feedback_covariance(), gate_.samples()};
    }
    if (auto* v = std::get_if<Verdict>(&fb)) {
      end_on(*v);
      return;
    }
    b = driver_->state()->b;
    fused = feedback(model, controller.loading, std::get<control::Vec6>(fb), rest, b, a);
    a = fused.a;
  }
}

control::AveragingRule ArmService::averaging(const control::ControllerConfig& k,
                                             const rod::WireParams& model) {
  control::AveragingRule rule;
  rule.samples = k.samples;
  rule.max_samples = k.max_samples;
  rule.target_resolution = k.target_resolution;
  rule.scale = rod::normalise(model, control::Vec6::Ones());
  return rule;
}

control::Feedback ArmService::feedback(const rod::WireParams& model, const control::Loading& load,
                                       const control::Vec6& a_avg, const Rest& rest, const control::Pose& b,
                                       const std::optional<control::Vec6>& seed) {
  control::BiasTracker* bias = nullptr;
  if (cfg_.fusion.enabled && cfg_.fusion.track_bias) {
    if (!bias_) bias_.emplace(cfg_.fusion.bias_std, cfg_.fusion.drift_std);
    bias_->predict(steady_ns());
    bias = &*bias_;
  }
  control::Feedback f = control::fused_feedback(model, load, cfg_.fusion, a_avg, rest.covariance,
                                                rest.samples, b, seed, bias, true);
  if (!f.ok) spdlog::warn("ftwire-arm: feedback from the wrench alone: {}", f.error);
  if (f.ok && !f.consistent)
    spdlog::warn("ftwire-arm: wrench and pose disagree (chi2 {:.1f} over {} samples): contact or model error",
                 f.chi2, rest.samples);
  return f;
}

std::optional<std::uint64_t> ArmService::hold() {
  if (auto s = driver_->state()) {
    const std::uint64_t id = next_command_id_++;
    last_sent_id_.store(id);
    if (!driver_->hold(s->b, id)) spdlog::error("ftwire-arm: hold command {} was not published", id);
    if (ctx_ != nullptr) ctx_->health->count_out();
    return id;
  }
  spdlog::warn("ftwire-arm: cannot hold: no ArmState received yet");
  return std::nullopt;
}

std::uint64_t ArmService::send(const control::Pose& target) {
  const std::uint64_t id = next_command_id_++;
  last_sent_id_.store(id);
  if (!driver_->send(target, id)) spdlog::error("ftwire-arm: GripperCommand {} was not published", id);
  if (ctx_ != nullptr) ctx_->health->count_out();
  return id;
}

void ArmService::status(const Request& r, std::uint8_t state, double progress, double error, int step,
                        int waypoint, const std::string& reason) {
  wire_msgs::msg::TaskStatus s;
  s.header().stamp(dds::to_msg_time(dds::now_ns()));
  s.header().frame_id("base_wire");
  s.request_id(r.request_id());
  s.client(r.client());
  s.state(state);
  s.progress(std::isfinite(progress) ? progress : 0.0);
  s.error(error);
  s.step(static_cast<std::uint32_t>(std::max(0, step)));
  s.waypoint(static_cast<std::uint32_t>(std::max(0, waypoint)));
  s.reason(reason);
  if (status_pub_) status_pub_->publish(s);
  if (ctx_ != nullptr) ctx_->health->count_out();
}

void ArmService::reply_stop_request(const std::string& reason) {
  std::optional<Request> req;
  {
    std::lock_guard lock(mutex_);
    req = std::move(stop_request_);
    stop_request_.reset();
  }
  if (req) status(*req, S::SUCCEEDED, 1.0, NAN, 0, 0, reason);
}

}  // namespace ftwire::arm
