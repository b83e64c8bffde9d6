#pragma once
/// @file `ftwire-identify`: wires the online estimator of η = (c1, c2, c3, L)
/// (common/identification) to DDS.
///
/// Consumes: WireState (topics::kWireState; only flags == 0 and finite samples are used),
/// ArmState (topics::kArmState: b and `moving`), ServiceCommand (topics::kServiceCommand, verbs
/// `reset` and `status`, target "ftwire-identify" or "*").
/// Produces: WireParams (topics::kParams, latched) after every update that gives an estimate,
/// ServiceReply (topics::kServiceReply).
///
/// Sampling (mode `rest`, default): a sample (ã, b̃) is taken once per rest period: when the
/// arm has reported `moving == false` with an unchanged b for `settle_s`, the valid wire states
/// received during the next `window_s` are averaged (at least `min_window_states` of them) and
/// paired with that b. The arm must move (or b change by more than the pose tolerance) before
/// the next sample. Mode `rate`: a sample every 1/rate_hz s from the valid wire states of the
/// last `window_s` and the latest b, whether the arm moves or not (only for slow motions).
///
/// Threads: DDS callbacks only copy data and queue finished samples; a worker thread owns the
/// Estimator, runs update(), publishes WireParams and writes the state file, so a slow update
/// never blocks a callback. The state file (persistence.hpp) is read at start: a restarted
/// service republishes its last estimate at once.
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_log.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/service/service.hpp"

namespace ftwire::services {

/// Sampling rule configuration (see the file comment). Times in s, tolerances in m and rad.
struct SamplingConfig {
  enum class Mode { kRest, kRate };
  Mode mode = Mode::kRest;
  double settle_s = 0.3;             ///< rest: time at rest (moving false, b unchanged) before averaging
  double window_s = 0.2;             ///< averaging window of the wire states
  int min_window_states = 3;         ///< fewer valid states in a window → no sample
  double rate_hz = 2.0;              ///< rate: samples per second
  double arm_timeout_s = 0.5;        ///< an ArmState older than this means "arm unknown": no sample
  double pose_tolerance_m = 1e-4;    ///< b changing by more than this restarts the rest period
  double pose_tolerance_rad = 1e-3;  ///< same, for the rotation angle
};

class IdentifyService final : public service::Service {
 public:
  IdentifyService() = default;
  ~IdentifyService() override;

  std::string name() const override { return "ftwire-identify"; }
  std::string describe() const override;
  void configure(const config::Config& section) override;
  void start(service::Context& ctx) override;
  void stop() override;

 private:
  struct Command {
    std::uint64_t request_id = 0;
    std::string client;
    std::string verb;
  };
  /// Snapshot of the worker's state for `status` (guarded by mutex_).
  struct Summary {
    int samples = 0;
    int updates = 0;
    identification::Estimate estimate;
    std::string last_error;
  };

  void on_arm(const wire_msgs::msg::ArmState& m);
  void on_state(const wire_msgs::msg::WireState& m);
  void on_command(const wire_msgs::msg::ServiceCommand& c);
  void reply(const Command& c, bool ok, const std::string& message);
  void run();  ///< worker thread
  void process(const std::vector<identification::Sample>& batch);
  void do_reset(const Command& c);
  void publish(const identification::Estimate& e);
  void persist();
  void set_error(const std::string& e);
  void update_summary();
  [[nodiscard]] std::string status_json() const;

  // Configuration.
  SamplingConfig sampling_;
  identification::EstimatorConfig estimator_config_;
  std::filesystem::path state_file_;  ///< empty: no persistence
  /// `<state_file>.held`: present while sampling is held (`hold`), so a hold survives a restart;
  /// empty without a state file.
  std::filesystem::path hold_file() const;
  /// Writes (held) or removes the hold marker; an error message on failure.
  std::optional<std::string> persist_hold(bool held) const;
  int max_updates_per_sample_ = 3;
  std::string frame_id_ = "base_wire";
  /// Gravity in the world frame, m/s² (estimator.gravity.world), rotated into the base wire
  /// frame with each ArmState's base_world for the gravity-aware model.
  geometry::Vec3 gravity_world_{0.0, 0.0, -identification::kStandardGravity};

  // Runtime.
  service::Context* ctx_ = nullptr;
  std::unique_ptr<identification::Estimator> estimator_;  ///< worker only (after start)
  std::unique_ptr<dds::Publisher<wire_msgs::msg::WireParamsPubSubType>> params_pub_;  ///< worker only
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ServiceReplyPubSubType>> reply_pub_;
  dds::RequestLog<wire_msgs::msg::ServiceReply> request_log_;  ///< a resent command runs once
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>> arm_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> state_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ServiceCommandPubSubType>> command_sub_;

  // Sampling state (DDS callbacks; guarded by sample_mutex_).
  std::mutex sample_mutex_;
  bool arm_known_ = false;
  bool arm_moving_ = true;
  geometry::Pose arm_b_ = geometry::Pose::Identity();
  geometry::Mat3 arm_base_R_ = geometry::Mat3::Identity();  ///< base wire frame in the world (ArmState)
  std::int64_t arm_receive_ns_ = 0;                         ///< steady clock
  std::int64_t rest_since_ns_ = 0;                          ///< steady clock; 0 = not at rest
  bool rest_sampled_ = false;  ///< a sample was already taken in this rest period
  std::vector<std::pair<std::int64_t, geometry::Vec6>> window_;  ///< (steady ns, a), valid only
  std::int64_t last_rate_sample_ns_ = 0;

  // Worker inbox (guarded by mutex_).
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<identification::Sample> inbox_;
  std::deque<Command> resets_;
  bool stop_ = false;
  Summary summary_;
  std::thread thread_;

  std::atomic<std::uint64_t> received_{0};
  std::atomic<std::uint64_t> rejected_flagged_{0};
  std::atomic<std::uint64_t> rejected_nonfinite_{0};
  std::atomic<std::uint64_t> rejected_samples_{0};
  std::atomic<std::uint64_t> samples_taken_{0};
  std::atomic<std::uint64_t> published_{0};
  /// `hold`: no new samples (the estimate stays latched) until `resume`; e.g. while a task runs
  /// on the identified model, so that samples taken during it cannot change the model mid-task.
  std::atomic<bool> held_{false};
  std::atomic<std::uint64_t> held_states_{0};
};

}  // namespace ftwire::services
