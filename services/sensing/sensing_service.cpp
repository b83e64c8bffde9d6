#include "sensing_service.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <sstream>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/sensing/calibration.hpp"
#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/pipeline_config.hpp"
#include "ftwire/service/logging.hpp"

namespace ftwire::services {
namespace wf = estimation::wire_flags;
namespace C = wire_msgs::msg::WireState_Constants;

static_assert(wf::kNan == C::FLAG_NAN && wf::kSaturated == C::FLAG_SATURATED && wf::kSpike == C::FLAG_SPIKE &&
                  wf::kStale == C::FLAG_STALE && wf::kUncalibrated == C::FLAG_UNCALIBRATED &&
                  wf::kLost == C::FLAG_LOST && wf::kDeviceStatus == C::FLAG_DEVICE_STATUS &&
                  wf::kNoOrientation == C::FLAG_NO_ORIENTATION && wf::kMalformed == C::FLAG_MALFORMED &&
                  wf::kTaring == C::FLAG_TARING && wf::kInvalidMask == C::INVALID_MASK,
              "wire_state_flags.hpp must mirror WireState_Constants");

std::uint32_t to_wire_flags(std::uint32_t s, bool calibrated) {
  std::uint32_t w = 0;
  if (s & sensing::kFlagNonFinite) w |= wf::kNan;
  if (s & sensing::kFlagSaturated) w |= wf::kSaturated;
  if (s & sensing::kFlagSpike) w |= wf::kSpike;
  if (s & sensing::kFlagStale) w |= wf::kStale;
  if (s & sensing::kFlagGap) w |= wf::kLost;
  if (s & sensing::kFlagDeviceStatus) w |= wf::kDeviceStatus;
  if (s & sensing::kFlagNoOrientation) w |= wf::kNoOrientation;
  if (s & sensing::kFlagMalformed) w |= wf::kMalformed;
  if (s & sensing::kFlagTaring) w |= wf::kTaring;
  if (!calibrated) w |= wf::kUncalibrated;
  return w;
}

namespace {

/// Sensing flags that raise a SENSOR_FAULT event.
constexpr std::uint32_t kFaultFlags = sensing::kFlagNonFinite | sensing::kFlagSaturated |
                                      sensing::kFlagSpike | sensing::kFlagStale | sensing::kFlagDeviceStatus;

/// The pipeline parser's "sensing config: key 'x.y': why" → the service's one-line format
/// "config error: <file>: key 'ftwire-sensing.pipeline.x.y': why".
config::ConfigError pipeline_error(const config::Config& section, const std::string& message) {
  std::string m = message;
  const std::string prefix = "sensing config: ";
  if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
  const std::string key = "key '";
  if (auto pos = m.find(key); pos != std::string::npos) {
    m.insert(pos + key.size(), section.path("pipeline") + ".");
  } else {
    m = "key '" + section.path("pipeline") + "': " + m;
  }
  return config::ConfigError("config error: " + section.file() + ": " + m);
}

}  // namespace

SensingService::~SensingService() { stop(); }

std::string SensingService::describe() const {
  const std::string in = driver_kind_ == Driver::kSim
                             ? std::string(dds::topics::kRawWrench)
                             : "netft " + netft_.address + ":" + std::to_string(netft_.port);
  return "consumes " + in + ", " + std::string(dds::topics::kArmState) + ", " +
         std::string(dds::topics::kServiceCommand) + "; produces " + std::string(dds::topics::kWireState) +
         ", " + std::string(dds::topics::kEvents) + ", " + std::string(dds::topics::kServiceReply);
}

void SensingService::configure(const config::Config& s) {
  s.allow_only(
      {"driver", "source", "frame_id", "netft", "pipeline", "tare_timeout_s", "fault_event_interval_s"});
  const auto driver = s.get<std::string>("driver", "sim");
  if (driver == "sim") {
    driver_kind_ = Driver::kSim;
  } else if (driver == "netft") {
    driver_kind_ = Driver::kNetFt;
  } else {
    throw s.error("driver", "must be 'sim' or 'netft' (got '" + driver + "')");
  }
  source_ = s.get<std::string>("source", driver);
  frame_id_ = s.get<std::string>("frame_id", "base_wire");
  tare_timeout_s_ = s.number("tare_timeout_s", 5.0, 0.01, 3600.0);
  fault_event_interval_s_ = s.number("fault_event_interval_s", 1.0, 0.0, 3600.0);

  const auto n = s.section("netft");
  n.allow_only({"address", "port", "counts_per_force", "counts_per_torque", "status_mask"});
  netft_ = sensing::NetFtConfig{};
  netft_.address = n.get<std::string>("address", netft_.address);
  netft_.port = static_cast<std::uint16_t>(n.number("port", netft_.port, 1, 65535));
  netft_.counts_per_force = n.number("counts_per_force", netft_.counts_per_force, 1e-9, 1e12);
  netft_.counts_per_torque = n.number("counts_per_torque", netft_.counts_per_torque, 1e-9, 1e12);
  netft_.status_mask =
      static_cast<std::uint32_t>(n.number("status_mask", netft_.status_mask, 0, 4294967295.0));
  if (driver_kind_ == Driver::kNetFt && !n.has("address"))
    throw n.error("address", "missing (driver is netft)");

  // The pipeline section is parsed by the sensing library from the raw YAML of the file.
  YAML::Node node;
  std::string base_dir = ".";
  if (s.has("pipeline")) {
    try {
      node = YAML::LoadFile(s.file())[name()]["pipeline"];
    } catch (const YAML::Exception& e) {
      throw config::ConfigError("config error: " + s.file() + ": " + e.what());
    }
    base_dir = std::filesystem::path(s.file()).parent_path().string();
    if (base_dir.empty()) base_dir = ".";
  }
  pipeline_config_ = sensing::PipelineConfig{};
  if (node && !node.IsNull()) {
    if (auto e = sensing::parse_pipeline_config(node, pipeline_config_, base_dir))
      throw pipeline_error(s, *e);
  }
  netft_.stale_timeout_s = pipeline_config_.faults.stale_timeout_s;
  if (auto e = netft_.validate()) throw n.error("", *e);
  // Builds the pipeline now so an unreadable calibration file is a configuration error.
  std::string error;
  pipeline_ = sensing::Pipeline::create(pipeline_config_, error);
  if (!pipeline_) throw pipeline_error(s, error);
  calibrated_ = pipeline_config_.calibration.source != sensing::CalibrationConfig::Source::kNone;
}

void SensingService::start(service::Context& ctx) {
  ctx_ = &ctx;
  auto& p = ctx.participant;
  state_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::WireStatePubSubType>>(
      p, dds::topics::kWireState, dds::Role::kSensorStream);
  event_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::EventPubSubType>>(p, dds::topics::kEvents,
                                                                                 dds::Role::kReliable);
  reply_pub_ = std::make_unique<dds::Publisher<wire_msgs::msg::ServiceReplyPubSubType>>(
      p, dds::topics::kServiceReply, dds::Role::kReliable);

  if (driver_kind_ == Driver::kSim) {
    sensing::QueuedDriverConfig qc;
    qc.name = "sim";
    qc.stale_timeout_s = pipeline_config_.faults.stale_timeout_s;
    auto q = std::make_unique<sensing::QueuedDriver>(qc);
    queued_ = q.get();
    driver_ = std::move(q);
  } else {
    driver_ = std::make_unique<sensing::NetFtDriver>(netft_);
  }
  if (auto e = driver_->start()) throw std::runtime_error(*e);

  pipeline_->start_clock(dds::now_ns());
  thread_ = std::thread([this] { run(); });

  arm_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>>(
      p, dds::topics::kArmState, dds::Role::kSensorStream,
      [this](const wire_msgs::msg::ArmState& m, const dds::SampleMeta&) {
        const geometry::Mat3 R = dds::from_msg(m.base_world()).linear();
        std::lock_guard lock(inbox_mutex_);
        pending_orientation_ = R;
      });
  command_sub_ = std::make_unique<dds::Subscriber<wire_msgs::msg::ServiceCommandPubSubType>>(
      p, dds::topics::kServiceCommand, dds::Role::kReliable,
      [this](const wire_msgs::msg::ServiceCommand& c, const dds::SampleMeta&) { on_command(c); });
  if (driver_kind_ == Driver::kSim) {
    raw_sub_ = std::make_unique<dds::Subscriber<geometry_msgs::msg::WrenchStampedPubSubType>>(
        p, dds::topics::kRawWrench, dds::Role::kSensorStream,
        [this](const geometry_msgs::msg::WrenchStamped& m, const dds::SampleMeta&) { on_raw(m); });
  }
}

void SensingService::on_raw(const geometry_msgs::msg::WrenchStamped& m) {
  sensing::WrenchSample s;
  s.stamp_ns = dds::from_msg_time(m.header().stamp());
  s.sequence = raw_counter_.fetch_add(1) + 1;
  s.wrench = dds::from_wrench(m.wrench());
  queued_->push(s);
  if (ctx_ != nullptr) ctx_->health->count_in();
}

void SensingService::on_command(const wire_msgs::msg::ServiceCommand& c) {
  if (c.target() != name() && c.target() != "*") return;
  if (!request_log_.admit(c, *reply_pub_)) return;
  Command cmd{c.request_id(), c.client(), c.verb(), c.argument()};
  if (cmd.verb == "tare") {
    std::lock_guard lock(inbox_mutex_);
    pending_tares_.push_back(cmd);
    tare_requested_ = true;
    return;
  }
  if (cmd.verb == "reload-calibration") {
    std::string error;
    auto cal = load_calibration(cmd.argument, error);
    if (!cal && !error.empty()) {
      reply(cmd, false, error);
      return;
    }
    {
      std::lock_guard lock(inbox_mutex_);
      pending_calibration_ = cal;
      calibration_changed_ = true;
    }
    reply(cmd, true, cal ? "calibration '" + cal->type() + "' loaded" : "calibration: none");
    return;
  }
  reply(cmd, false, "unknown verb '" + cmd.verb + "' (expected: tare, reload-calibration)");
}

std::shared_ptr<const sensing::Calibration> SensingService::load_calibration(const std::string& argument,
                                                                             std::string& error) {
  const auto& cc = pipeline_config_.calibration;
  std::string path = argument;
  if (path.empty()) {
    if (cc.source == sensing::CalibrationConfig::Source::kLinear) {
      return std::make_shared<sensing::LinearCalibration>(cc.gain, cc.offset);
    }
    if (cc.source == sensing::CalibrationConfig::Source::kNone) {
      error = "no calibration file configured (pass a path as the argument)";
      return nullptr;
    }
    path = cc.file;
  }
  std::unique_ptr<sensing::Calibration> cal = sensing::load_calibration(path, error);
  if (!cal) return nullptr;
  return cal;
}

void SensingService::reply(const Command& c, bool ok, const std::string& message) {
  wire_msgs::msg::ServiceReply r;
  r.header().stamp(dds::to_msg_time(dds::now_ns()));
  r.request_id(c.request_id);
  r.client(c.client);
  r.service(name());
  r.ok(ok);
  r.message(message);
  request_log_.record(r);
  reply_pub_->publish(r);
  spdlog::info("{}: {} from {} -> {}: {}", name(), c.verb, c.client, ok ? "ok" : "refused", message);
}

void SensingService::publish_state(const sensing::ProcessedSample& ps, std::int64_t raw_stamp_ns) {
  wire_msgs::msg::WireState m;
  m.header().stamp(dds::to_msg_time(ps.stamp_ns));
  m.header().frame_id(frame_id_);
  m.a(dds::to_array(ps.wrench));
  m.source(source_);
  m.flags(to_wire_flags(ps.flags, calibrated_));
  m.seq(++seq_);
  m.raw_stamp(dds::to_msg_time(raw_stamp_ns));
  state_pub_->publish(m);
  ctx_->health->count_out();
  published_.fetch_add(1, std::memory_order_relaxed);
  if (!sensing::is_valid(ps.flags)) flagged_.fetch_add(1, std::memory_order_relaxed);
  if (ps.flags & kFaultFlags) raise_fault(ps.stamp_ns, ps.flags);
}

void SensingService::raise_fault(std::int64_t stamp_ns, std::uint32_t flags) {
  ++faults_since_event_;
  const std::int64_t now = dds::now_ns();
  const auto interval = static_cast<std::int64_t>(fault_event_interval_s_ * 1e9);
  if (last_fault_event_ns_ != 0 && now - last_fault_event_ns_ < interval) return;
  last_fault_event_ns_ = now;
  wire_msgs::msg::Event e;
  e.header().stamp(dds::to_msg_time(stamp_ns));
  e.header().frame_id(frame_id_);
  e.kind(wire_msgs::msg::Event_Constants::SENSOR_FAULT);
  e.source(name());
  e.text("sensor fault: " + sensing::flags_to_string(flags) + " (" + std::to_string(faults_since_event_) +
         " faulty sample(s) since the last report)");
  e.value(static_cast<double>(faults_since_event_));
  event_pub_->publish(e);
  ctx_->health->set_error(e.text());
  faults_since_event_ = 0;
}

void SensingService::run() {
  using namespace std::chrono;
  const auto poll_timeout = milliseconds(
      std::clamp(static_cast<int>(pipeline_config_.faults.stale_timeout_s * 1000.0 / 4.0), 1, 10));
  std::vector<sensing::WrenchSample> batch;
  batch.reserve(64);
  // Clock of the samples (the sim's stamps may not be wall time): the last sample's stamp plus
  // the steady time since it arrived; before any sample, wall time.
  std::int64_t clock_base_ns = dds::now_ns();
  auto clock_base_steady = steady_clock::now();
  std::int64_t last_raw_stamp = 0;
  bool was_taring = false;

  while (!stop_.load()) {
    {
      std::lock_guard lock(inbox_mutex_);
      if (pending_orientation_) {
        if (!pipeline_->set_base_orientation(*pending_orientation_)) {
          ctx_->health->set_error("arm state: base orientation is not a rotation (ignored)");
        }
        pending_orientation_.reset();
      }
      if (calibration_changed_) {
        pipeline_->set_calibration(pending_calibration_);
        calibrated_ = pending_calibration_ != nullptr;
        calibration_changed_ = false;
      }
      if (tare_requested_) {
        pipeline_->request_tare();
        for (auto& c : pending_tares_) active_tares_.push_back(std::move(c));
        pending_tares_.clear();
        tare_requested_ = false;
        tare_deadline_ns_ = dds::now_ns() + static_cast<std::int64_t>(tare_timeout_s_ * 1e9);
        was_taring = true;
      }
    }

    batch.clear();
    const std::size_t n = driver_->poll(batch, poll_timeout);
    for (const auto& s : batch) {
      const sensing::ProcessedSample ps = pipeline_->process(s);
      publish_state(ps, s.stamp_ns);
      last_raw_stamp = s.stamp_ns;
      clock_base_ns = s.stamp_ns;
      clock_base_steady = steady_clock::now();
    }
    if (n == 0) {
      const std::int64_t now_sample_clock =
          clock_base_ns + duration_cast<nanoseconds>(steady_clock::now() - clock_base_steady).count();
      if (auto hb = pipeline_->check_stale(now_sample_clock)) publish_state(*hb, last_raw_stamp);
    } else if (driver_kind_ == Driver::kNetFt) {
      ctx_->health->count_in(n);
    }

    if (was_taring && !pipeline_->tare().in_progress()) {
      const auto& b = pipeline_->tare().bias();
      std::ostringstream msg;
      msg << "tare done: bias (sensor frame, N·m, N) = [" << b(0) << ", " << b(1) << ", " << b(2) << ", "
          << b(3) << ", " << b(4) << ", " << b(5) << "]";
      for (const auto& c : active_tares_) reply(c, true, msg.str());
      active_tares_.clear();
      was_taring = false;
    } else if (was_taring && dds::now_ns() > tare_deadline_ns_) {
      for (const auto& c : active_tares_) {
        reply(c, false,
              "tare timed out: not enough valid samples within " + std::to_string(tare_timeout_s_) + " s");
      }
      active_tares_.clear();
      // The tare keeps collecting; it completes silently if samples come back.
      was_taring = false;
    }
  }
}

bool SensingService::tick(service::Context& ctx) {
  const auto st = driver_->stats();
  if (!st.last_error.empty()) ctx.health->set_error(st.last_error);
  return true;
}

void SensingService::stop() {
  // Endpoints feeding the thread first, then the thread, then the driver.
  raw_sub_.reset();
  arm_sub_.reset();
  command_sub_.reset();
  stop_.store(true);
  if (driver_) driver_->stop();
  if (thread_.joinable()) thread_.join();
  if (driver_ && driver_kind_ == Driver::kSim) {
    const auto st = driver_->stats();
    spdlog::info("{}: {} raw sample(s), {} wire state(s) published, {} flagged invalid, {} lost", name(),
                 st.received, published_.load(), flagged_.load(), st.lost);
  }
  driver_.reset();
  queued_ = nullptr;
  state_pub_.reset();
  event_pub_.reset();
  reply_pub_.reset();
}

}  // namespace ftwire::services
