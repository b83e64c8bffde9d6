#pragma once
/// @file The whole system as child processes on a private DDS domain — what `ftwire demo` and
/// `ftwire experiment …` share: pick a free domain, write the services' configuration, start and
/// supervise the children, wait for their health, identify the wire, send TaskRequests to
/// ftwire-arm and wait for their final TaskStatus, plan with ftwire-plan, read the simulator's
/// truth, stop everything cleanly (also on Ctrl-C and when a child dies).
///
/// Frames and units: wire states a (N·m, N, torque first) and poses b in the base gripper's wire
/// frame (m); times in seconds since the System was created.
#include <signal.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "ftwire/collision/scene.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/process/child_process.hpp"
#include "ftwire/rod/wire_params.hpp"
#include "ftwire/sim/wire.hpp"
#include "system/config.hpp"

namespace ftwire::cli::system {

/// Thrown to end a run early (interrupt, dead child, timeout, middleware); the message is the reason.
struct Abort : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// SIGINT/SIGTERM set a flag that System::check() turns into Abort("interrupted").
void install_interrupt_handler();
bool interrupted();

/// Excitation of `ftwire identify --excite` (nominal parameters: what the caller pretends to know).
struct IdentifyOptions {
  int poses = 10;
  double timeout_s = 10.0;       ///< the command's wait for the estimate after the last pose
  double nominal_c = 0.0;        ///< N·m², used for c1, c2, c3
  double nominal_length = 0.0;   ///< m
  double max_translation = 0.1;  ///< m
  double max_rotation = 0.6;     ///< rad
  double limit_s = 180.0;        ///< whole step
  bool hold = true;              ///< afterwards, hold ftwire-identify's sampling (its `hold` verb)
  /// Excitations at most: another one (other poses, the samples kept) while not converged.
  int attempts = 2;
};

/// The latched WireParams after identification.
struct Identified {
  rod::WireParams params;     ///< c (N·m²), L (m)
  std::array<double, 3> c{};  ///< N·m²
  std::array<double, 3> sigma_c{};
  double sigma_length = 0.0;  ///< m
  bool converged = false;
  unsigned samples = 0;
  double seconds = 0.0;
};

/// End of one task sent to ftwire-arm.
struct TaskResult {
  std::optional<wire_msgs::msg::TaskStatus> last;  ///< last status of this request
  bool timed_out = false;                          ///< no terminal status in time (a STOP was sent)
  bool reached = false;                            ///< SUCCEEDED
  int steps = 0;
  double error = 0.0;  ///< final ‖a_g − ã‖, normalised A metric
  std::string reason;  ///< ftwire-arm's reason, or "timeout"
  double seconds = 0.0;
};

class System {
 public:
  /// `dir`: output folder (absolute or relative; logs in dir/logs); `client`: name on the task and
  /// plan topics; `seed`: picks the first domain probed when none is fixed.
  System(const std::string& dir, std::string client, std::uint64_t seed);
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  [[nodiscard]] double elapsed() const;
  /// One progress line "[  12.3s] text" on stdout.
  void say(const std::string& s) const;
  [[nodiscard]] const std::string& dir() const { return dir_; }
  [[nodiscard]] const std::string& client() const { return client_; }
  [[nodiscard]] int domain() const { return domain_; }

  /// DDS Security for the whole system (call before open_domain): this process and `ftwire identify
  /// --excite` use the operator identity, every service its own (`dds.security.dir` in the
  /// configuration file), all from `pki_dir`, a deploy/security/make-pki.sh folder.
  void use_security(const std::string& pki_dir);
  [[nodiscard]] const std::string& security_dir() const { return security_dir_; }
  /// Picks a domain that no ftwire service uses (no Health writer within 3 s): `fixed` ≥ 0 must
  /// be free, else the first free one of 180..229 from 180 + seed % 50. Creates the participant.
  void open_domain(int fixed);
  /// Writes dir/ftwire.yaml (see config.hpp) for this domain; returns the simulated wire.
  const sim::Wire& write_config(const SystemConfig& config);
  [[nodiscard]] const sim::Wire& wire() const { return wire_; }
  /// Creates the readers and writers; `on_state` (optional) sees every WireState on the
  /// middleware's thread.
  void connect(std::function<void(const wire_msgs::msg::WireState&)> on_state = {});
  /// Starts every service of the configuration with --config dir/ftwire.yaml.
  void start_children();
  /// Throws Abort when interrupted or when a child has exited (with its last stderr line).
  void check();
  void sleep_checked(std::chrono::milliseconds d);
  /// Waits until every service reports a healthy state and, under DDS Security, until every
  /// service has authenticated every other and this process (see wait_authenticated); then,
  /// with `sensor_check`, prints the mean measured wire state against the truth (evaluation only).
  void wait_healthy(bool sensor_check, std::chrono::seconds timeout = std::chrono::seconds(60));
  /// Runs `ftwire identify --excite` and returns the latched parameters.
  Identified identify(const IdentifyOptions& o);
  /// Sends `verb` to the service named `target` (ServiceCommand) and returns its reply message;
  /// throws Abort when the service refuses or does not answer within `timeout_s`.
  std::string command(const std::string& target, const std::string& verb, double timeout_s = 5.0);
  /// Latest valid (unflagged) wire state, waiting up to `tries` × 50 ms.
  std::optional<geometry::Vec6> valid_wire_state(int tries = 100);
  std::optional<geometry::Pose> arm_pose();
  std::optional<wire_msgs::msg::WireTruth> truth() { return truth_->latest(); }
  std::optional<wire_msgs::msg::WireShape> shape() { return shape_->latest(); }
  /// Events (collision, snap, …) received since the last call.
  std::vector<wire_msgs::msg::Event> take_events() { return events_->take_all(); }
  /// Waits until ftwire-arm subscribes the task requests (and its status writer matched us).
  void wait_for_arm(std::chrono::seconds timeout = std::chrono::seconds(20));
  /// Publishes `req` (request id and client filled in) and waits for its terminal TaskStatus;
  /// `on_status` sees every status of this request as it arrives. After `timeout_s` a STOP is
  /// sent and the result says "timeout".
  TaskResult run_task(wire_msgs::msg::TaskRequest req, double timeout_s,
                      const std::function<void(const wire_msgs::msg::TaskStatus&)>& on_status = {});
  /// run_task in two halves: publish (returns the request id) …
  std::uint64_t send_task(wire_msgs::msg::TaskRequest req);
  /// … and wait. `poll` (optional) runs every 10 ms on this thread; when it returns true the wait
  /// ends at once (no STOP sent, reason "abandoned").
  TaskResult wait_task(std::uint64_t request_id, double timeout_s,
                       const std::function<void(const wire_msgs::msg::TaskStatus&)>& on_status = {},
                       const std::function<bool()>& poll = {});
  /// Sends `signo` to the child `name` (SIGKILL: a fault), reaps it (SIGKILL after 5 s), and
  /// takes it off the supervision, so that check() does not abort on it; returns its exit code
  /// (128 + 9 after SIGKILL). Throws Abort when unknown.
  int kill_child(const std::string& name, int signo = SIGKILL);
  /// Starts a child killed by kill_child again (same command line; logs `<name>-<n>`), in its
  /// place in the stop order.
  void restart_child(const std::string& name);
  /// The System's participant, for an experiment's own readers.
  [[nodiscard]] const std::shared_ptr<dds::Participant>& participant() const { return participant_; }
  /// The latest WireParams (latched) and how many were received so far.
  std::optional<wire_msgs::msg::WireParams> params() { return params_->latest(); }
  [[nodiscard]] std::uint64_t params_received() const { return params_->received(); }
  /// Publishes the scene on the latched scene topic (the simulator's obstacles).
  void publish_scene(const collision::Scene& scene);
  /// Sends a PlanRequest to ftwire-plan and waits for its result (nothing on timeout).
  std::optional<wire_msgs::msg::PlanResult> plan(wire_msgs::msg::PlanRequest req, double timeout_s);
  /// Stops every child (reverse start order: the simulator last); returns the first
  /// "<name> exited with code N", or "" when all stopped cleanly.
  std::string stop_children();
  /// stop_children() and releases every DDS entity (no callback runs after this).
  std::string shutdown();

 private:
  /// Under DDS Security: waits until each service's health lists every other participant of
  /// the system as authenticated. Fast DDS 2.9 never retries a handshake that stalled (seen on a
  /// loaded 2-core machine: ftwire-sim and ftwire-arm discovered each other and never
  /// authenticated, so the arm received no ArmState); a service whose health reports a stalled
  /// handshake with another of ours is stopped (SIGTERM, so the others drop its participant) and
  /// started again, whose fresh participant handshakes anew. Of the two, the one started later
  /// goes (the simulator keeps its world); at most three restarts.
  void wait_authenticated(std::chrono::seconds timeout);
  /// One run of `ftwire identify --excite` (attempt 1, 2, …: its seed and log name); throws
  /// Abort when the whole identification, started at `t`, exceeds o.limit_s.
  void excite(const IdentifyOptions& o, int attempt, std::chrono::steady_clock::time_point t);

  std::string dir_;
  std::string client_;
  std::uint64_t seed_;
  int domain_ = -1;
  std::string security_dir_;  ///< make-pki.sh folder, empty = security off
  sim::Wire wire_;
  std::vector<std::string> services_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, std::unique_ptr<process::ChildProcess>>> children_;
  std::map<std::string, std::size_t> killed_;  ///< taken off by kill_child: name → place in the start order
  std::map<std::string, int> restarts_;        ///< restarts per child (log names)
  unsigned long long next_id_ = 1;
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::HealthPubSubType>> health_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> state_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireTruthPubSubType>> truth_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireShapePubSubType>> shape_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireParamsPubSubType>> params_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::TaskStatusPubSubType>> status_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::EventPubSubType>> events_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::TaskRequestPubSubType>> task_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ScenePubSubType>> scene_;
  std::unique_ptr<dds::Requester<wire_msgs::msg::PlanRequestPubSubType, wire_msgs::msg::PlanResultPubSubType>>
      planner_;
  std::unique_ptr<
      dds::Requester<wire_msgs::msg::ServiceCommandPubSubType, wire_msgs::msg::ServiceReplyPubSubType>>
      commander_;
};

}  // namespace ftwire::cli::system
