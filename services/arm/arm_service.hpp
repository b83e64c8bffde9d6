#pragma once
/// @file ftwire-arm: runs control::TaskController tasks from TaskRequest over DDS. Thin: the
/// control law, the feedback rule and the safety checks live in common/control.
///
/// Threads: DDS callbacks only record (requests, wire states, arm states, params, events) under
/// one mutex and wake the worker; the worker runs one task at a time and is the only one that
/// sends gripper commands and task status.
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <variant>

#include "arm_config.hpp"
#include "dds_driver.hpp"
#include "ftwire/control/controller.hpp"
#include "ftwire/control/feedback_gate.hpp"
#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/service/service.hpp"
#include "pose_stamped_driver.hpp"

namespace ftwire::arm {

class ArmService : public service::Service {
 public:
  std::string name() const override { return "ftwire-arm"; }
  std::string describe() const override;
  void configure(const config::Config& section) override { cfg_ = read_arm_config(section); }
  void start(service::Context& ctx) override;
  bool tick(service::Context& ctx) override;
  void stop() override;

 private:
  using Request = wire_msgs::msg::TaskRequest;
  /// Averaged feedback ã, or why waiting for it ended.
  using Feedback = std::variant<control::Vec6, control::Verdict>;
  /// What the gate knew about the average at rest: its covariance (if estimated) and size.
  struct Rest {
    std::optional<control::Mat6> covariance;
    int samples = 0;
  };

  void on_request(const Request& r);
  void on_wire_state(const wire_msgs::msg::WireState& m);
  void on_arm_state(const control::DriverState& m);
  void on_params(const wire_msgs::msg::WireParams& m);
  void on_event(const wire_msgs::msg::Event& m);

  void worker();
  void run_task(const Request& r);
  /// Waits (lock held on entry and exit) for the gate's feedback or a reason to stop.
  Feedback wait_feedback(std::unique_lock<std::mutex>& lock, const Request& r);
  /// The gate's averaging rule for controller settings k and the model's normalisation.
  static control::AveragingRule averaging(const control::ControllerConfig& k, const rod::WireParams& model);
  /// The controller's feedback at rest: ã fused with the measured pose b (cfg_.fusion), logged
  /// when the fusion fails (then ã alone) or the two measurements disagree.
  control::Feedback feedback(const rod::WireParams& model, const control::Loading& load,
                             const control::Vec6& a_avg, const Rest& rest, const control::Pose& b,
                             const std::optional<control::Vec6>& seed);
  /// Sends a command holding the arm's last reported pose (if any); returns its id.
  std::optional<std::uint64_t> hold();
  std::uint64_t send(const control::Pose& target);
  void status(const Request& r, std::uint8_t state, double progress, double error, int step, int waypoint,
              const std::string& reason);
  void reply_stop_request(const std::string& reason);

  ArmConfig cfg_;
  service::Context* ctx_ = nullptr;

  std::mutex mutex_;
  std::condition_variable cv_;
  bool quit_ = false;
  std::optional<Request> pending_;       ///< newest task request not yet started
  std::optional<Request> stop_request_;  ///< a STOP not yet handled
  bool task_active_ = false;
  std::optional<control::Verdict> event_;    ///< collision/snap/refused command during the active task
  std::uint64_t task_first_command_id_ = 0;  ///< id of the active task's first command
  control::FeedbackGate gate_{1, 0.5};
  std::optional<control::BiasTracker> bias_;  ///< worker only: the sensor's drift, across tasks
  rod::WireParams params_;
  std::optional<std::int64_t> last_arm_ns_;
  /// Any WireState (valid or not) received since this process started: until the first one, a
  /// task waits up to start_timeout for its feedback stream to match instead of stale_timeout.
  bool wire_heard_ = false;
  std::uint64_t next_command_id_ = 1;
  /// Id of the last command sent, 0 before the first. Written by the worker (before the command
  /// goes out, so a refusal can never arrive first), read by the ArmState listener: atomic (a
  /// data race TSan found when it was a worker-only optional).
  std::atomic<std::uint64_t> last_sent_id_{0};

  std::unique_ptr<dds::Publisher<wire_msgs::msg::TaskStatusPubSubType>> status_pub_;
  std::unique_ptr<control::Driver> driver_;  ///< DdsArmDriver or PoseStampedArmDriver (cfg_.driver.type)
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> wire_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>> params_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::EventPubSubType>> event_sub_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::TaskRequestPubSubType>> request_sub_;
  std::thread worker_;
};

}  // namespace ftwire::arm
