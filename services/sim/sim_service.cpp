#include "sim_service.hpp"

#include <spdlog/spdlog.h>
#include <wire_msgs/msg/Event.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include "ftwire/bridge/scene.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/sim/world_config_yaml.hpp"

namespace ftwire::services {
namespace {
std::uint8_t event_kind(sim::EventType t) {
  namespace C = wire_msgs::msg::Event_Constants;
  switch (t) {
    case sim::EventType::kSnap:
      return C::SNAP;
    case sim::EventType::kCollision:
      return C::COLLISION;
    case sim::EventType::kCommandRefused:
      return C::WORKSPACE;
    case sim::EventType::kSolverFailure:
      return C::SNAP;
    default:
      return C::INFO;
  }
}

/// Exactly the same pose message (a refresh re-sends the command unchanged).
bool same_pose(const geometry_msgs::msg::Pose& x, const geometry_msgs::msg::Pose& y) {
  const auto& p = x.position();
  const auto& q = y.position();
  const auto& r = x.orientation();
  const auto& o = y.orientation();
  return p.x() == q.x() && p.y() == q.y() && p.z() == q.z() && r.x() == o.x() && r.y() == o.y() &&
         r.z() == o.z() && r.w() == o.w();
}
}  // namespace

std::string SimService::describe() const {
  return "simulated world (" + world_config_.preset + ", " +
         (mode_ == Mode::kLockstep ? "lockstep" : "realtime") +
         "): consumes gripper commands, scene; produces raw wrench, markers, arm state, truth, events";
}

void SimService::configure(const config::Config& c) {
  c.allow_only({"mode", "tick", "speed", "truth_rate_hz", "world"});
  const auto mode = c.get<std::string>("mode", "realtime");
  if (mode == "realtime") {
    mode_ = Mode::kRealtime;
  } else if (mode == "lockstep") {
    mode_ = Mode::kLockstep;
  } else {
    throw c.error("mode", "expected 'realtime' or 'lockstep', got '" + mode + "'");
  }
  tick_s_ = c.number("tick", 0.01, 1e-4, 1.0);
  speed_ = c.number("speed", 1.0, 0.01, 100.0);
  truth_rate_hz_ = c.number("truth_rate_hz", 20.0, 0.1, 1000.0);
  try {
    world_config_ = sim::parse_world_config(c.section("world").to_yaml(), c.file() + ": " + c.path("world"));
  } catch (const std::exception& e) {
    throw config::ConfigError(std::string("config error: ") + e.what());
  }
}

void SimService::start(service::Context& ctx) {
  ctx_ = &ctx;
  try {
    world_ = std::make_unique<sim::World>(world_config_);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("world: ") + e.what());
  }
  t0_wall_ns_ = dds::now_ns();
  auto& p = ctx.participant;
  raw_ = std::make_unique<decltype(raw_)::element_type>(p, dds::topics::kRawWrench, dds::Role::kSensorStream);
  markers_ =
      std::make_unique<decltype(markers_)::element_type>(p, dds::topics::kMarkers, dds::Role::kSensorStream);
  arm_ = std::make_unique<decltype(arm_)::element_type>(p, dds::topics::kArmState, dds::Role::kSensorStream);
  truth_ = std::make_unique<decltype(truth_)::element_type>(p, dds::topics::kTruth, dds::Role::kSensorStream);
  events_ = std::make_unique<decltype(events_)::element_type>(p, dds::topics::kEvents, dds::Role::kReliable);
  replies_ =
      std::make_unique<decltype(replies_)::element_type>(p, dds::topics::kServiceReply, dds::Role::kReliable);
  commands_in_ = std::make_unique<decltype(commands_in_)::element_type>(
      p, dds::topics::kGripperCommand, dds::Role::kCommand,
      [this](const wire_msgs::msg::GripperCommand& c, const dds::SampleMeta&) { on_command(c); });
  scene_in_ = std::make_unique<decltype(scene_in_)::element_type>(
      p, dds::topics::kScene, dds::Role::kLatched,
      [this](const wire_msgs::msg::Scene& s, const dds::SampleMeta&) {
        std::lock_guard lock(mutex_);
        pending_scene_ = s;
        ctx_->health->count_in();
      });
  service_in_ = std::make_unique<decltype(service_in_)::element_type>(
      p, dds::topics::kServiceCommand, dds::Role::kReliable,
      [this](const wire_msgs::msg::ServiceCommand& c, const dds::SampleMeta&) { on_service_command(c); });
  publish_outputs();
  thread_ = std::thread([this] { run(); });
}

void SimService::on_command(const wire_msgs::msg::GripperCommand& c) {
  std::lock_guard lock(mutex_);
  pending_commands_.push_back(c);
  ctx_->health->count_in();
  cv_.notify_all();
}

void SimService::on_service_command(const wire_msgs::msg::ServiceCommand& c) {
  if (c.target() != name() && c.target() != "*") return;
  if (!request_log_.admit(c, *replies_)) return;
  if (c.verb() == "step" && mode_ == Mode::kLockstep) {
    std::lock_guard lock(mutex_);
    pending_steps_.push_back(c);
    cv_.notify_all();
    return;
  }
  wire_msgs::msg::ServiceReply r;
  r.request_id(c.request_id());
  r.client(c.client());
  r.service(name());
  if (c.verb() == "time") {
    r.ok(true);
    std::lock_guard lock(mutex_);
    r.message(std::to_string(world_->time_ns()));
  } else {
    r.ok(false);
    r.message("unknown verb '" + c.verb() + "'" + (c.verb() == "step" ? " (not in lockstep mode)" : ""));
  }
  answer(r);
}

void SimService::answer(const wire_msgs::msg::ServiceReply& r) {
  request_log_.record(r);
  replies_->publish(r);
}

void SimService::run() {
  using clock = std::chrono::steady_clock;
  auto next = clock::now();
  const auto period =
      std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(tick_s_ / speed_));
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (mode_ == Mode::kRealtime) {
      next += period;
      cv_.wait_until(lock, next, [this] { return stopping_; });
      if (stopping_) break;
      lock.unlock();
      advance(1);
      if (clock::now() > next + 10 * period) next = clock::now();  // overrun: do not try to catch up
      lock.lock();
    } else {
      cv_.wait(lock, [this] { return stopping_ || !pending_steps_.empty() || !pending_commands_.empty(); });
      if (stopping_) break;
      std::optional<wire_msgs::msg::ServiceCommand> step;
      if (!pending_steps_.empty()) {
        step = pending_steps_.front();
        pending_steps_.pop_front();
      }
      lock.unlock();
      int n = 0;
      if (step) {
        try {
          n = std::max(0, std::stoi(step->argument()));
        } catch (const std::exception&) {
          n = -1;
        }
      }
      if (n > 0) advance(n);
      if (!step) advance(0);  // commands only: apply them now so ArmState reflects them
      if (step) {
        wire_msgs::msg::ServiceReply r;
        r.request_id(step->request_id());
        r.client(step->client());
        r.service(name());
        r.ok(n >= 0);
        r.message(n >= 0 ? std::to_string(world_->time_ns()) : "step: argument must be a tick count");
        answer(r);
      }
      lock.lock();
    }
  }
}

void SimService::advance(int n) {
  std::deque<wire_msgs::msg::GripperCommand> commands;
  std::optional<wire_msgs::msg::Scene> scene;
  {
    std::lock_guard lock(mutex_);
    commands.swap(pending_commands_);
    scene.swap(pending_scene_);
  }
  if (scene) {
    std::string error;
    if (auto s = bridge::from_msg(*scene, &error)) {
      try {
        world_->set_scene(*s);
        spdlog::info("scene: {} obstacle(s)", s->obstacles.size());
      } catch (const std::exception& e) {
        ctx_->health->set_error(std::string("scene refused: ") + e.what());
      }
    } else {
      ctx_->health->set_error("scene refused: " + error);
    }
  }
  const auto now = std::chrono::steady_clock::now();
  for (const auto& c : commands) {
    last_command_rx_ = now;
    if (!c.hold() && last_motion_ && c.request_id() == last_motion_->request_id() &&
        same_pose(c.target(), last_motion_->target()))
      continue;  // a refresh of the last motion command: its controller is alive
    last_command_id_ = c.request_id();
    watchdog_s_ = 0.0;
    if (c.hold()) {
      world_->hold();
      arm_status_ = "ok";
      continue;
    }
    last_motion_ = c;
    const auto result = world_->command(dds::from_msg(c.target()));
    arm_status_ = result.accepted ? "ok" : "refused: " + result.reason;
    if (result.accepted && std::isfinite(c.refresh_timeout()) && c.refresh_timeout() > 0.0)
      watchdog_s_ = c.refresh_timeout();
    if (!result.accepted) spdlog::warn("command {} refused: {}", c.request_id(), result.reason);
  }
  // The commander went silent during a motion (dead or cut off): stop where the arm is.
  if (watchdog_s_ > 0.0 && mode_ == Mode::kRealtime && world_->arm_state().moving &&
      now - last_command_rx_ > std::chrono::duration<double>(watchdog_s_)) {
    char why[128];
    std::snprintf(why, sizeof why, "halted: command %llu not refreshed within %.3f s",
                  static_cast<unsigned long long>(last_command_id_), watchdog_s_);
    world_->hold();
    arm_status_ = why;
    spdlog::warn("{}", why);
    watchdog_s_ = 0.0;
  }
  for (int i = 0; i < n; ++i) {
    world_->step(tick_s_);
    since_truth_s_ += tick_s_;
  }
  publish_outputs();
}

void SimService::publish_outputs() {
  const auto stamp = [this](std::int64_t sim_ns) { return dds::to_msg_time(t0_wall_ns_ + sim_ns); };
  for (const auto& s : world_->take_wrench_samples()) {
    geometry_msgs::msg::WrenchStamped w;
    w.header().stamp(stamp(s.stamp_ns));
    w.header().frame_id("ft_sensor");
    w.wrench(dds::to_wrench(s.wrench));
    raw_->publish(w);
    ctx_->health->count_out();
  }
  const auto truth = world_->ground_truth();
  const geometry::Pose world_to_base = truth.base_in_world.inverse();
  for (const auto& f : world_->take_marker_frames()) {
    wire_msgs::msg::MarkerSet m;
    m.header().stamp(stamp(f.stamp_ns));
    m.header().frame_id("base_wire");
    for (const auto& p : f.points) m.markers().push_back(dds::to_point(world_to_base * p));
    m.ordered(false);
    markers_->publish(m);
    ctx_->health->count_out();
  }
  for (const auto& e : world_->take_events()) {
    if (e.type == sim::EventType::kCommandAccepted || e.type == sim::EventType::kGoalReached) continue;
    wire_msgs::msg::Event ev;
    ev.header().stamp(stamp(e.stamp_ns));
    ev.header().frame_id("base_wire");
    ev.kind(event_kind(e.type));
    ev.source(name());
    ev.text(std::string(sim::to_string(e.type)) + ": " + e.message);
    ev.wrench_jump(dds::to_array(e.a_after - e.a_before));
    events_->publish(ev);
    spdlog::info("event {}", ev.text());
  }
  if (since_truth_s_ + 1e-12 < 1.0 / truth_rate_hz_) return;
  since_truth_s_ = 0.0;
  const auto arm = world_->arm_state();
  wire_msgs::msg::ArmState a;
  a.header().stamp(stamp(truth.stamp_ns));
  a.header().frame_id("world");
  a.base_world(dds::to_msg(truth.base_in_world));
  a.second_world(dds::to_msg(truth.base_in_world * arm.b));
  a.b(dds::to_msg(arm.b));
  a.moving(arm.moving);
  a.last_command_id(last_command_id_);
  a.status(arm.blocked ? "blocked: " + arm.blocked_reason : arm_status_);
  arm_->publish(a);
  wire_msgs::msg::WireTruth t;
  t.header().stamp(stamp(truth.stamp_ns));
  t.header().frame_id("base_wire");
  t.a(dds::to_array(truth.a));
  for (const auto& p : truth.points) t.points().push_back(dds::to_point(p));
  t.b(dds::to_msg(truth.b));
  t.stable(truth.stable);
  t.in_contact(truth.in_contact);
  const auto& wire = world_->config().wire;
  t.c({wire.c.x(), wire.c.y(), wire.c.z()});
  t.length(wire.L);
  truth_->publish(t);
  ctx_->health->count_out(2);
}

bool SimService::tick(service::Context&) { return true; }

void SimService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  service_in_.reset();
  scene_in_.reset();
  commands_in_.reset();
}

}  // namespace ftwire::services
