#pragma once
/// @file `ftwire-sensing`: wires the sensing library (common/sensing) to DDS.
///
/// Consumes: raw wrench (topics::kRawWrench, geometry_msgs/WrenchStamped, SENSOR frame) when
/// `driver: sim`, or an ATI Net F/T over UDP when `driver: netft`; ArmState (base gripper's
/// world orientation, for gravity compensation); ServiceCommand verbs `tare` and
/// `reload-calibration` addressed to "ftwire-sensing" or "*".
/// Produces: WireState on topics::kWireState, one per raw sample (flagged samples are published
/// with their flag, never dropped) plus stale heartbeats while the sensor is silent;
/// ServiceReply; Event SENSOR_FAULT (rate-limited).
///
/// Threads: DDS callbacks only enqueue (raw samples into the QueuedDriver, orientation and
/// commands into mutex-protected slots); one processing thread owns the Pipeline, polls the
/// driver and publishes, so a sample is processed as soon as it arrives.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_log.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/sensing/ft_driver.hpp"
#include "ftwire/sensing/netft_driver.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sensing/queued_driver.hpp"
#include "ftwire/service/service.hpp"

namespace ftwire::services {

/// Maps the sensing library's flag bitmask (ftwire::sensing flags.hpp) to WireState.flags
/// (ftwire::estimation wire_state_flags.hpp). `calibrated`: a calibration is applied.
std::uint32_t to_wire_flags(std::uint32_t sensing_flags, bool calibrated);

class SensingService final : public service::Service {
 public:
  SensingService() = default;
  ~SensingService() override;

  std::string name() const override { return "ftwire-sensing"; }
  std::string describe() const override;
  void configure(const config::Config& section) override;
  void start(service::Context& ctx) override;
  bool tick(service::Context& ctx) override;
  void stop() override;

 private:
  enum class Driver { kSim, kNetFt };
  struct Command {
    std::uint64_t request_id = 0;
    std::string client;
    std::string verb;
    std::string argument;
  };

  void run();  ///< processing thread
  void publish_state(const sensing::ProcessedSample& p, std::int64_t raw_stamp_ns);
  void reply(const Command& c, bool ok, const std::string& message);
  void on_command(const wire_msgs::msg::ServiceCommand& cmd);
  void on_raw(const geometry_msgs::msg::WrenchStamped& msg);
  void raise_fault(std::int64_t stamp_ns, std::uint32_t flags);
  /// Loads the calibration for `reload-calibration`; nullptr + error on failure.
  std::shared_ptr<const sensing::Calibration> load_calibration(const std::string& argument,
                                                               std::string& error);

  // Configuration.
  Driver driver_kind_ = Driver::kSim;
  std::string source_;
  std::string frame_id_ = "base_wire";
  sensing::NetFtConfig netft_;
  sensing::PipelineConfig pipeline_config_;
  double tare_timeout_s_ = 5.0;
  double fault_event_interval_s_ = 1.0;

  // Runtime.
  service::Context* ctx_ = nullptr;
  std::unique_ptr<sensing::FtDriver> driver_;
  sensing::QueuedDriver* queued_ = nullptr;  ///< driver_ when driver is sim
  std::unique_ptr<sensing::Pipeline> pipeline_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireStatePubSubType>> state_pub_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::EventPubSubType>> event_pub_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ServiceReplyPubSubType>> reply_pub_;
  dds::RequestLog<wire_msgs::msg::ServiceReply> request_log_;  ///< a resent command runs once
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::WrenchStampedPubSubType>> raw_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>> arm_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ServiceCommandPubSubType>> command_sub_;

  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::atomic<std::uint32_t> raw_counter_{0};  ///< sim driver: arrival sequence number

  // Handed from DDS callbacks to the processing thread.
  std::mutex inbox_mutex_;
  std::optional<geometry::Mat3> pending_orientation_;
  std::vector<Command> pending_tares_;
  bool tare_requested_ = false;
  std::shared_ptr<const sensing::Calibration> pending_calibration_;
  bool calibration_changed_ = false;

  // Processing thread only.
  std::uint64_t seq_ = 0;
  bool calibrated_ = false;
  std::vector<Command> active_tares_;
  std::int64_t tare_deadline_ns_ = 0;
  std::int64_t last_fault_event_ns_ = 0;
  std::uint64_t faults_since_event_ = 0;
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> flagged_{0};
};

}  // namespace ftwire::services
