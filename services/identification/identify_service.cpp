#include "identify_service.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/persistence.hpp"
#include "ftwire/service/logging.hpp"

namespace ftwire::services {
namespace {

namespace id = identification;

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Default state file: $XDG_STATE_HOME/ftwire/identify-state.json, else
/// $HOME/.local/state/ftwire/identify-state.json, else ./ftwire-identify-state.json.
std::string default_state_file() {
  if (const char* x = std::getenv("XDG_STATE_HOME"); x != nullptr && *x != '\0')
    return std::string(x) + "/ftwire/identify-state.json";
  if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0')
    return std::string(h) + "/.local/state/ftwire/identify-state.json";
  return "ftwire-identify-state.json";
}

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

std::string cost_name(id::CostKind k) { return k == id::CostKind::kAbsolute ? "absolute" : "differential"; }

}  // namespace

IdentifyService::~IdentifyService() { stop(); }

std::string IdentifyService::describe() const {
  using namespace dds::topics;
  return "consumes " + std::string(kWireState) + ", " + std::string(kArmState) + ", " +
         std::string(kServiceCommand) + "; produces " + std::string(kParams) + " (latched), " +
         std::string(kServiceReply) + " (sampling " +
         (sampling_.mode == SamplingConfig::Mode::kRest ? "at rest" : "at a fixed rate") + ", cost " +
         cost_name(estimator_config_.cost.kind) + ", state file " +
         (state_file_.empty() ? std::string("none") : state_file_.string()) + ")";
}

void IdentifyService::configure(const config::Config& s) {
  s.allow_only({"state_file", "sampling", "estimator", "max_updates_per_sample", "frame_id"});
  state_file_ = s.get<std::string>("state_file", default_state_file());
  const double mups = s.number("max_updates_per_sample", 3, 1, 100);
  if (std::floor(mups) != mups) throw s.error("max_updates_per_sample", "must be an integer");
  max_updates_per_sample_ = static_cast<int>(mups);
  frame_id_ = s.get<std::string>("frame_id", "base_wire");

  const auto m = s.section("sampling");
  m.allow_only({"mode", "settle_s", "window_s", "min_window_states", "rate_hz", "arm_timeout_s",
                "pose_tolerance_m", "pose_tolerance_rad"});
  sampling_ = SamplingConfig{};
  const auto mode = m.get<std::string>("mode", "rest");
  if (mode == "rest") {
    sampling_.mode = SamplingConfig::Mode::kRest;
  } else if (mode == "rate") {
    sampling_.mode = SamplingConfig::Mode::kRate;
  } else {
    throw m.error("mode", "must be 'rest' or 'rate' (got '" + mode + "')");
  }
  sampling_.settle_s = m.number("settle_s", sampling_.settle_s, 0.0, 60.0);
  sampling_.window_s = m.number("window_s", sampling_.window_s, 1e-3, 60.0);
  const double mws = m.number("min_window_states", sampling_.min_window_states, 1, 1e6);
  if (std::floor(mws) != mws) throw m.error("min_window_states", "must be an integer");
  sampling_.min_window_states = static_cast<int>(mws);
  sampling_.rate_hz = m.number("rate_hz", sampling_.rate_hz, 1e-3, 100.0);
  sampling_.arm_timeout_s = m.number("arm_timeout_s", sampling_.arm_timeout_s, 1e-3, 60.0);
  sampling_.pose_tolerance_m = m.number("pose_tolerance_m", sampling_.pose_tolerance_m, 0.0, 1.0);
  sampling_.pose_tolerance_rad = m.number("pose_tolerance_rad", sampling_.pose_tolerance_rad, 0.0, 3.2);

  // Estimator: a JSON EstimatorConfig file (all fields optional), then YAML overrides.
  const auto e = s.section("estimator");
  e.allow_only({"file", "seed", "round", "cost", "max_samples", "particles", "bounds", "gravity", "noise",
                "wrench_offset"});
  estimator_config_ = id::EstimatorConfig{};
  if (e.has("file")) {
    const auto file = e.get<std::string>("file", "");
    std::ifstream in(file);
    if (!in) throw e.error("file", "cannot read '" + file + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    try {
      estimator_config_ = id::config_from_json_text(ss.str());
    } catch (const std::exception& ex) {
      throw e.error("file", std::string("'") + file + "': " + ex.what());
    }
  }
  if (e.has("seed")) {
    const double seed = e.number("seed", 1, 0, 9.007199254740992e15);
    if (std::floor(seed) != seed) throw e.error("seed", "must be a non-negative integer");
    estimator_config_.seed = static_cast<std::uint64_t>(seed);
  }
  estimator_config_.round = e.get<bool>("round", estimator_config_.round);
  if (e.has("cost")) {
    const auto cost = e.get<std::string>("cost", "absolute");
    if (cost == "absolute") {
      estimator_config_.cost.kind = id::CostKind::kAbsolute;
    } else if (cost == "differential") {
      estimator_config_.cost.kind = id::CostKind::kDifferential;
    } else {
      throw e.error("cost", "must be 'absolute' or 'differential' (got '" + cost + "')");
    }
  }
  if (e.has("max_samples")) {
    const double n = e.number("max_samples", 60, 0, 1e6);
    if (std::floor(n) != n) throw e.error("max_samples", "must be an integer");
    estimator_config_.max_samples = static_cast<int>(n);
  }
  if (e.has("particles")) {
    const double n = e.number("particles", 20, 2, 1e4);
    if (std::floor(n) != n) throw e.error("particles", "must be an integer");
    estimator_config_.pso.particles = static_cast<int>(n);
  }
  if (e.has("wrench_offset")) {
    const auto o = e.get<std::string>("wrench_offset", "none");
    if (o == "none") {
      estimator_config_.cost.wrench_offset = id::WrenchOffset::kNone;
    } else if (o == "constant") {
      estimator_config_.cost.wrench_offset = id::WrenchOffset::kConstant;
    } else if (o == "linear") {
      estimator_config_.cost.wrench_offset = id::WrenchOffset::kLinear;
    } else {
      throw e.error("wrench_offset", "must be 'none', 'constant' or 'linear' (got '" + o + "')");
    }
  }
  // Gravity-aware model: the weight per length is known (material), the direction comes from
  // the base gripper's orientation in every ArmState (base_world) and gravity in the world.
  const auto g = e.section("gravity");
  g.allow_only({"enabled", "line_density_kg_m", "world"});
  auto& gm = estimator_config_.cost.gravity;
  gm.enabled = g.get<bool>("enabled", gm.enabled);
  gm.line_density_kg_m = g.number("line_density_kg_m", gm.line_density_kg_m, 0.0, 1e3);
  gravity_world_ = vec3(g.numbers("world", 3, {gravity_world_(0), gravity_world_(1), gravity_world_(2)}));
  const auto nz = e.section("noise");
  nz.allow_only({"enabled", "torque_Nm", "force_N", "rotation_rad", "translation_m"});
  auto& nw = estimator_config_.cost.noise;
  nw.enabled = nz.get<bool>("enabled", nw.enabled);
  nw.torque_Nm = nz.number("torque_Nm", nw.torque_Nm, 1e-12, 1e3);
  nw.force_N = nz.number("force_N", nw.force_N, 1e-12, 1e3);
  nw.rotation_rad = nz.number("rotation_rad", nw.rotation_rad, 1e-12, 10.0);
  nw.translation_m = nz.number("translation_m", nw.translation_m, 1e-12, 10.0);
  const auto b = e.section("bounds");
  b.allow_only({"c_min", "c_max", "L_min", "L_max"});
  auto& bounds = estimator_config_.bounds;
  const auto& bc = bounds;
  bounds.c_min = vec3(b.numbers("c_min", 3, {bc.c_min(0), bc.c_min(1), bc.c_min(2)}));
  bounds.c_max = vec3(b.numbers("c_max", 3, {bc.c_max(0), bc.c_max(1), bc.c_max(2)}));
  bounds.L_min = b.number("L_min", bounds.L_min, 1e-6, 1e3);
  bounds.L_max = b.number("L_max", bounds.L_max, 1e-6, 1e3);
  if (auto err = estimator_config_.validate()) throw e.error("", *err);
}

void IdentifyService::start(service::Context& ctx) {
  ctx_ = &ctx;
  auto& p = ctx.participant;
  using namespace dds::topics;

  // Restore the persisted state (same configuration only), else start fresh.
  estimator_ = std::make_unique<id::Estimator>(estimator_config_);
  std::string restore_note;
  bool restored = false;
  if (!state_file_.empty() && std::filesystem::exists(state_file_)) {
    id::LoadResult loaded = id::load_state(state_file_);
    if (!loaded.estimator) {
      restore_note = "state file not restored: " + loaded.error;
    } else if (id::config_to_json_text(loaded.estimator->config()) !=
               id::config_to_json_text(estimator_config_)) {
      restore_note = "state file " + state_file_.string() +
                     " not restored: it was written with another estimator configuration";
    } else {
      estimator_ = std::make_unique<id::Estimator>(std::move(*loaded.estimator));
      restored = true;
      spdlog::info("{}: restored {} samples, {} updates from {}", name(), estimator_->samples().size(),
                   estimator_->state().updates, state_file_.string());
    }
  }
  // An operator's hold survives a crash and a restart with the estimate it froze: a restarted
  // service that sampled again would move a latched estimate (e.g. frozen before a contact
  // task). Without that estimate (no state file: a fresh start; or one not restored) a hold
  // would only keep the service from ever identifying: the marker is dropped.
  if (const auto marker = hold_file(); !marker.empty() && std::filesystem::exists(marker)) {
    if (restored) {
      held_.store(true);
      spdlog::info("{}: sampling held ({} exists; `resume` lifts it)", name(), marker.string());
    } else {
      std::error_code ec;
      std::filesystem::remove(marker, ec);
      spdlog::info("{}: hold marker {} dropped: no restored estimate to keep latched", name(),
                   marker.string());
    }
  }
  if (!restore_note.empty()) {
    spdlog::warn("{}: {}", name(), restore_note);
    ctx.health->set_error(restore_note);
  }

  params_pub_ =
      std::make_unique<dds::Publisher<wire_msgs::msg::WireParamsPubSubType>>(p, kParams, dds::Role::kLatched);
  reply_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::ServiceReplyPubSubType>>(p, kServiceReply,
                                                                                        dds::Role::kReliable);
  if (estimator_->estimate().ok()) publish(estimator_->estimate());  // a restart republishes at once
  {
    std::lock_guard lock(mutex_);
    stop_ = false;
    summary_.last_error = restore_note;
  }
  update_summary();
  thread_ = std::thread([this] { run(); });

  arm_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>>(
      p, kArmState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::ArmState& m, const dds::SampleMeta&) { on_arm(m); });
  state_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>>(
      p, kWireState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::WireState& m, const dds::SampleMeta&) { on_state(m); });
  command_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ServiceCommandPubSubType>>(
      p, kServiceCommand, dds::Role::kReliable,
      [this](const wire_msgs::msg::ServiceCommand& c, const dds::SampleMeta&) { on_command(c); });
}

void IdentifyService::stop() {
  // Subscribers first: no callback may run while the worker goes away.
  command_sub_.reset();
  state_sub_.reset();
  arm_sub_.reset();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  params_pub_.reset();
  reply_pub_.reset();
}

void IdentifyService::on_arm(const wire_msgs::msg::ArmState& m) {
  const geometry::Pose b = dds::from_msg(m.b());
  const std::int64_t now = steady_ns();
  std::lock_guard lock(sample_mutex_);
  bool restart = m.moving() || !arm_known_ || arm_moving_ ||
                 now - arm_receive_ns_ > static_cast<std::int64_t>(sampling_.arm_timeout_s * 1e9);
  if (!restart) {
    const geometry::Pose d = arm_b_.inverse() * b;
    restart = d.translation().norm() > sampling_.pose_tolerance_m ||
              geometry::log_so3(d.linear()).norm() > sampling_.pose_tolerance_rad;
  }
  if (restart) {
    // Moving, first state, stale arm or a new pose: a new rest period starts (if at rest).
    rest_since_ns_ = m.moving() ? 0 : now;
    rest_sampled_ = false;
    if (sampling_.mode == SamplingConfig::Mode::kRest) window_.clear();
    arm_b_ = b;
  }
  if (sampling_.mode == SamplingConfig::Mode::kRate) arm_b_ = b;
  arm_base_R_ = dds::from_msg(m.base_world()).linear();
  arm_known_ = true;
  arm_moving_ = m.moving();
  arm_receive_ns_ = now;
}

void IdentifyService::on_state(const wire_msgs::msg::WireState& m) {
  received_.fetch_add(1, std::memory_order_relaxed);
  ctx_->health->count_in();
  const geometry::Vec6 a = dds::from_array(m.a());
  if (!estimation::wire_flags::is_valid(m.flags())) {
    rejected_flagged_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!a.allFinite()) {
    rejected_nonfinite_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (held_.load()) {
    held_states_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::int64_t now = steady_ns();
  const auto window_ns = static_cast<std::int64_t>(sampling_.window_s * 1e9);
  std::optional<id::Sample> sample;
  {
    std::lock_guard lock(sample_mutex_);
    const bool arm_fresh =
        arm_known_ && now - arm_receive_ns_ <= static_cast<std::int64_t>(sampling_.arm_timeout_s * 1e9);
    if (sampling_.mode == SamplingConfig::Mode::kRest) {
      if (!arm_fresh || arm_moving_ || rest_since_ns_ == 0 || rest_sampled_) return;
      if (now - rest_since_ns_ < static_cast<std::int64_t>(sampling_.settle_s * 1e9)) return;
      window_.emplace_back(now, a);
      if (now - window_.front().first < window_ns ||
          static_cast<int>(window_.size()) < sampling_.min_window_states)
        return;
    } else {
      window_.emplace_back(now, a);
      while (!window_.empty() && now - window_.front().first > window_ns) window_.erase(window_.begin());
      if (!arm_fresh || now - last_rate_sample_ns_ < static_cast<std::int64_t>(1e9 / sampling_.rate_hz) ||
          static_cast<int>(window_.size()) < sampling_.min_window_states)
        return;
      last_rate_sample_ns_ = now;
    }
    geometry::Vec6 mean = geometry::Vec6::Zero();
    for (const auto& [t, x] : window_) mean += x;
    mean /= static_cast<double>(window_.size());
    id::Sample s;
    s.t = static_cast<double>(dds::from_msg_time(m.header().stamp())) * 1e-9;
    s.a = mean;
    s.b = arm_b_;
    // Gravity in the base wire frame: R_world_baseᵀ·g_world (only the loaded model uses it).
    if (estimator_config_.cost.gravity.enabled)
      s.gravity_base = geometry::Vec3(arm_base_R_.transpose() * gravity_world_);
    sample = s;
    if (sampling_.mode == SamplingConfig::Mode::kRest) {
      rest_sampled_ = true;
      window_.clear();
    }
  }
  samples_taken_.fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard lock(mutex_);
    inbox_.push_back(*sample);
  }
  cv_.notify_all();
}

void IdentifyService::on_command(const wire_msgs::msg::ServiceCommand& c) {
  if (c.target() != name() && c.target() != "*") return;
  if (!request_log_.admit(c, *reply_pub_)) return;
  Command cmd{c.request_id(), c.client(), c.verb()};
  if (cmd.verb == "reset") {
    {
      std::lock_guard lock(mutex_);
      resets_.push_back(cmd);
    }
    cv_.notify_all();
    return;
  }
  if (cmd.verb == "status") {
    reply(cmd, true, status_json());
    return;
  }
  if (cmd.verb == "hold" || cmd.verb == "resume") {
    const bool hold = cmd.verb == "hold";
    held_.store(hold);
    const auto marker_error = persist_hold(hold);
    if (marker_error) set_error(*marker_error);
    {
      // The rest period in progress is not sampled after a resume: it may have begun while held.
      std::lock_guard lock(sample_mutex_);
      rest_sampled_ = true;
      window_.clear();
    }
    reply(cmd, true,
          std::string(hold ? "sampling held; the estimate stays latched" : "sampling resumed") +
              (marker_error ? "; " + *marker_error : ""));
    return;
  }
  reply(cmd, false, "unknown verb '" + cmd.verb + "' (expected: reset, status, hold, resume)");
}

void IdentifyService::reply(const Command& c, bool ok, const std::string& message) {
  wire_msgs::msg::ServiceReply r;
  r.header().stamp(dds::to_msg_time(dds::now_ns()));
  r.request_id(c.request_id);
  r.client(c.client);
  r.service(name());
  r.ok(ok);
  r.message(message);
  request_log_.record(r);
  reply_pub_->publish(r);
  spdlog::info("{}: {} from {} -> {}", name(), c.verb, c.client, ok ? "ok" : "refused");
}

void IdentifyService::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    cv_.wait(lock, [&] { return stop_ || !inbox_.empty() || !resets_.empty(); });
    if (stop_) return;
    if (!resets_.empty()) {
      std::deque<Command> resets;
      resets.swap(resets_);
      inbox_.clear();  // samples taken before the reset belong to the old estimate
      lock.unlock();
      for (const auto& c : resets) do_reset(c);
      lock.lock();
      continue;
    }
    std::vector<id::Sample> batch(inbox_.begin(), inbox_.end());
    inbox_.clear();
    lock.unlock();
    process(batch);
    lock.lock();
  }
}

void IdentifyService::process(const std::vector<id::Sample>& batch) {
  for (const auto& s : batch) {
    if (auto why = estimator_->add_sample(s)) {
      rejected_samples_.fetch_add(1, std::memory_order_relaxed);
      set_error("sample refused: " + *why);
    }
  }
  // One update per batch of new samples; more on the same data while the estimate is ok but not
  // yet converged (the converged rule needs two agreeing updates), at most max_updates_per_sample.
  const id::Estimate* e = nullptr;
  for (int k = 0; k < max_updates_per_sample_; ++k) {
    {
      std::lock_guard lock(mutex_);
      if (stop_ || !resets_.empty()) break;
    }
    e = &estimator_->update();
    if (!e->ok() || e->converged) break;
  }
  if (e == nullptr) return;
  if (e->ok()) {
    publish(*e);
    ctx_->health->set_state(dds::HealthState::kOk);
    std::lock_guard lock(mutex_);
    summary_.last_error.clear();
  } else if (e->status != id::Status::kTooFewSamples) {  // too few: normal while warming up
    // Degenerate data: no WireParams; the reason goes to health and the status reply.
    set_error("update " + std::to_string(e->update) + ": " + std::string(id::to_string(e->status)) + ": " +
              e->message);
  }
  persist();
  update_summary();
}

void IdentifyService::do_reset(const Command& c) {
  estimator_->reset();
  std::string message = "estimator reset";
  bool ok = true;
  if (!state_file_.empty()) {
    std::error_code ec;
    std::filesystem::remove(state_file_, ec);
    if (ec) {
      ok = false;
      message += "; cannot delete " + state_file_.string() + ": " + ec.message();
    } else {
      message += "; " + state_file_.string() + " deleted";
    }
  }
  // Drop the latched estimate: a new writer has no history, so late joiners get nothing until
  // the next estimate (readers that already hold the old one keep it).
  params_pub_.reset();
  params_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::WireParamsPubSubType>>(
      ctx_->participant, dds::topics::kParams, dds::Role::kLatched);
  {
    std::lock_guard lock(sample_mutex_);
    rest_sampled_ = true;  // the current rest period's data predate the reset
    window_.clear();
  }
  {
    std::lock_guard lock(mutex_);
    summary_.last_error.clear();
  }
  update_summary();
  reply(c, ok, message);
}

void IdentifyService::publish(const id::Estimate& e) {
  wire_msgs::msg::WireParams m;
  m.header().stamp(dds::to_msg_time(dds::now_ns()));
  m.header().frame_id(frame_id_);
  m.c({e.c(0), e.c(1), e.c(2)});
  m.length(e.L);
  m.sigma_c({e.sigma_c(0), e.sigma_c(1), e.sigma_c(2)});
  m.sigma_length(e.sigma_L);
  m.samples(static_cast<std::uint32_t>(e.samples));
  m.converged(e.converged);
  std::ostringstream method;
  method << "pso+lm/" << cost_name(estimator_config_.cost.kind)
         << (estimator_config_.cost.gravity.enabled ? "+gravity" : "")
         << (estimator_config_.cost.noise.enabled ? "+noise" : "") << " cost=" << e.cost << " rms=" << e.rms
         << " samples=" << e.samples << " update=" << e.update;
  m.method(method.str());
  if (params_pub_->publish(m)) {
    ctx_->health->count_out();
    published_.fetch_add(1, std::memory_order_relaxed);
  }
  spdlog::info("{}: c = [{:.5g}, {:.5g}, {:.5g}] N·m², L = {:.5g} m, {} samples, {}converged ({})", name(),
               e.c(0), e.c(1), e.c(2), e.L, e.samples, e.converged ? "" : "not ", m.method());
}

std::filesystem::path IdentifyService::hold_file() const {
  if (state_file_.empty()) return {};
  auto marker = state_file_;
  marker += ".held";
  return marker;
}

std::optional<std::string> IdentifyService::persist_hold(bool held) const {
  const auto marker = hold_file();
  if (marker.empty()) return std::nullopt;
  std::error_code ec;
  if (!held) {
    std::filesystem::remove(marker, ec);
    if (ec) return "hold marker " + marker.string() + " not removed: " + ec.message();
    return std::nullopt;
  }
  if (marker.has_parent_path()) std::filesystem::create_directories(marker.parent_path(), ec);
  std::ofstream out(marker, std::ios::trunc);
  out << "held\n";
  out.close();
  if (!out) return "hold marker " + marker.string() + " not written: the hold will not survive a restart";
  return std::nullopt;
}

void IdentifyService::persist() {
  if (state_file_.empty()) return;
  std::error_code ec;
  if (state_file_.has_parent_path()) std::filesystem::create_directories(state_file_.parent_path(), ec);
  if (auto err = id::save_state(*estimator_, state_file_)) set_error("state not saved: " + *err);
}

void IdentifyService::set_error(const std::string& e) {
  spdlog::warn("{}: {}", name(), e);
  ctx_->health->set_error(e);
  std::lock_guard lock(mutex_);
  summary_.last_error = e;
}

void IdentifyService::update_summary() {
  // Worker (or start) only: the estimator is not touched by any other thread.
  std::lock_guard lock(mutex_);
  summary_.samples = static_cast<int>(estimator_->samples().size());
  summary_.updates = estimator_->state().updates;
  summary_.estimate = estimator_->estimate();
}

std::string IdentifyService::status_json() const {
  nlohmann::json j;
  Summary s;
  {
    std::lock_guard lock(mutex_);
    s = summary_;
  }
  const auto& e = s.estimate;
  j["samples"] = s.samples;
  j["updates"] = s.updates;
  j["status"] = std::string(id::to_string(e.status));
  if (!e.message.empty()) j["message"] = e.message;
  j["converged"] = e.converged;
  if (e.ok()) {
    j["c"] = {e.c(0), e.c(1), e.c(2)};
    j["L"] = e.L;
    j["sigma_c"] = {number_or_null(e.sigma_c(0)), number_or_null(e.sigma_c(1)), number_or_null(e.sigma_c(2))};
    j["sigma_L"] = number_or_null(e.sigma_L);
    j["cost"] = e.cost;
  } else {
    j["c"] = nullptr;
    j["L"] = nullptr;
  }
  j["last_error"] = s.last_error;
  j["wire_states"] = received_.load();
  j["rejected_flagged"] = rejected_flagged_.load();
  j["rejected_nonfinite"] = rejected_nonfinite_.load();
  j["rejected_samples"] = rejected_samples_.load();
  j["samples_taken"] = samples_taken_.load();
  j["held"] = held_.load();
  j["held_states"] = held_states_.load();
  j["published"] = published_.load();
  j["state_file"] = state_file_.string();
  return j.dump();
}

}  // namespace ftwire::services
