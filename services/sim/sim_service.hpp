#pragma once
/// @file ftwire-sim: the simulated world (common/sim World) on DDS. Thin: it moves messages in
/// and out of the World and owns the clock.
///
/// Clock: simulated time t starts at 0; every published stamp is t0_wall + t (ns), t0_wall the
/// wall-clock time at start, so stamps are comparable with the other services' clocks.
///   - realtime: a timer steps the world by `tick` seconds of wall time × `speed`;
///   - lockstep: the world advances only on a ServiceCommand `step <n>` (n ticks), replied to
///     when done — deterministic, as fast as the CPU allows, for tests and data collection.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_log.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/service/service.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::services {

class SimService : public service::Service {
 public:
  std::string name() const override { return "ftwire-sim"; }
  std::string describe() const override;
  void configure(const config::Config& section) override;
  void start(service::Context& ctx) override;
  bool tick(service::Context& ctx) override;
  void stop() override;

 private:
  enum class Mode { kRealtime, kLockstep };
  void run();
  /// Applies queued commands and scenes, then advances the world by n ticks and publishes.
  void advance(int n);
  void publish_outputs();
  void on_command(const wire_msgs::msg::GripperCommand& c);
  void on_service_command(const wire_msgs::msg::ServiceCommand& c);
  void answer(const wire_msgs::msg::ServiceReply& r);  ///< records the reply for resends, publishes it

  sim::WorldConfig world_config_;
  Mode mode_ = Mode::kRealtime;
  double tick_s_ = 0.01;         ///< simulated seconds per tick
  double speed_ = 1.0;           ///< realtime: simulated seconds per wall second
  double truth_rate_hz_ = 20.0;  ///< ground truth and arm state publication rate
  std::int64_t t0_wall_ns_ = 0;

  std::unique_ptr<sim::World> world_;
  service::Context* ctx_ = nullptr;
  std::unique_ptr<dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType>> raw_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::MarkerSetPubSubType>> markers_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireTruthPubSubType>> truth_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::EventPubSubType>> events_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ServiceReplyPubSubType>> replies_;
  dds::RequestLog<wire_msgs::msg::ServiceReply> request_log_;  ///< a resent `step` runs once
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::GripperCommandPubSubType>> commands_in_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ScenePubSubType>> scene_in_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ServiceCommandPubSubType>> service_in_;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::deque<wire_msgs::msg::GripperCommand> pending_commands_;
  std::optional<wire_msgs::msg::Scene> pending_scene_;
  std::deque<wire_msgs::msg::ServiceCommand> pending_steps_;  ///< lockstep `step n` requests
  std::uint64_t last_command_id_ = 0;
  /// The last motion command: a sample with its id and target is a refresh, not a new command.
  std::optional<wire_msgs::msg::GripperCommand> last_motion_;
  /// Watchdog of the executing motion (its refresh_timeout, s; 0 = none): halt when neither a
  /// refresh nor a new command arrived for that long (wall clock).
  double watchdog_s_ = 0.0;
  std::chrono::steady_clock::time_point last_command_rx_{};
  std::string arm_status_ = "ok";
  double since_truth_s_ = 1e9;
  std::thread thread_;
};

}  // namespace ftwire::services
