/// ftwire-arm as a child process over real DDS, with this test process as the simulator: an
/// exact-model arm and wire (GripperCommand in; ArmState, WireState by rod::shoot, Events out).
/// Checks goal reach, each safety stop by its cause, STOP, bad configuration and SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <functional>
#include <future>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using geometry::Pose;
using geometry::Vec6;
namespace C = wire_msgs::msg::TaskRequest_Constants;
namespace S = wire_msgs::msg::TaskStatus_Constants;
using Requester = dds::Requester<wire_msgs::msg::TaskRequestPubSubType, wire_msgs::msg::TaskStatusPubSubType>;

const rod::WireParams kWire{};  // Nitinol 2 mm, L = 0.82 m: both the plant and ftwire-arm's default model

Vec6 from_hat(double t1, double t2, double t3, double f1, double f2, double f3) {
  return rod::denormalise(kWire, (Vec6() << t1, t2, t3, f1, f2, f3).finished());
}
const Vec6 kStart = from_hat(0.2, 1.0, -0.5, 1.0, 3.0, -2.0);
const Vec6 kGoal = from_hat(-0.5, 0.5, 0.5, -2.0, 4.0, 1.0);  // straight line from kStart stable

/// The simulator: executes a command after move_time (20 ms unless set; moving = true
/// meanwhile), the wire follows
/// by shooting from the previous equilibrium. WireState at 100 Hz, ArmState at 50 Hz. With an
/// active `load` the wire is the gravity-loaded rod, and ArmState carries the base gripper's
/// world orientation (identity: g_base = g_world) when `report_base` is set. With `wire_on`
/// false no WireState is published until publish_wire(true).
class Sim {
 public:
  explicit Sim(std::shared_ptr<dds::Participant> p, control::Loading load = {}, bool report_base = false,
               bool wire_on = true)
      : load_(load),
        report_base_(report_base),
        a_(kStart),
        wire_on_(wire_on),
        arm_(p, dds::topics::kArmState, dds::Role::kSensorStream),
        wire_(p, dds::topics::kWireState, dds::Role::kSensorStream),
        events_(p, dds::topics::kEvents, dds::Role::kReliable),
        commands_(
            p, dds::topics::kGripperCommand, dds::Role::kCommand,
            [this](const wire_msgs::msg::GripperCommand& c, const dds::SampleMeta&) { on_command(c); }) {
    b_ = control::evaluate_model(kWire, load_, a_, false, false).tip;
    thread_ = std::thread([this] { run(); });
  }
  ~Sim() {
    quit_ = true;
    thread_.join();
  }
  /// Called (on the middleware thread) with the count of commands received, after each one.
  void on_command_count(std::function<void(int)> f) {
    std::lock_guard lock(mutex_);
    hook_ = std::move(f);
  }
  void publish_wire(bool on) { wire_on_ = on; }
  /// No WireState for `gap` from now on, then the stream resumes.
  void cut_wire_for(std::chrono::milliseconds gap) {
    std::lock_guard lock(mutex_);
    wire_back_ = std::chrono::steady_clock::now() + gap;
  }
  /// How long a command takes to execute from its arrival.
  void set_move_time(std::chrono::milliseconds t) {
    std::lock_guard lock(mutex_);
    move_time_ = t;
  }
  /// Hold commands received, and the arrival time of the first (dds::now_ns, 0 if none), and
  /// whether the arm was still moving on a command when it came.
  int holds() const { return holds_.load(); }
  std::int64_t first_hold_ns() const { return first_hold_ns_.load(); }
  bool first_hold_while_moving() const { return first_hold_while_moving_.load(); }
  /// Motion (not hold) commands received after dds::now_ns() `t_ns`.
  int motions_after(std::int64_t t_ns) const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(
        std::count_if(motion_ns_.begin(), motion_ns_.end(), [&](std::int64_t t) { return t > t_ns; }));
  }
  /// From now on the arm refuses every command (stays where it is), as an out-of-reach target.
  void refuse(bool on) { refuse_ = on; }
  void collision() {
    wire_msgs::msg::Event e;
    e.header().stamp(dds::to_msg_time(dds::now_ns()));
    e.kind(wire_msgs::msg::Event_Constants::COLLISION);
    e.source("test-sim");
    e.text("wire touched box 'table'");
    events_.publish(e);
  }
  int commands() const { return count_.load(); }
  Vec6 a() const {
    std::lock_guard lock(mutex_);
    return a_;
  }
  Pose b() const {
    std::lock_guard lock(mutex_);
    return b_;
  }
  Pose last_target() const {
    std::lock_guard lock(mutex_);
    return last_target_;
  }
  bool wait_for_commands(int n, std::chrono::milliseconds timeout) const {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (commands() < n) {
      if (std::chrono::steady_clock::now() > end) return false;
      std::this_thread::sleep_for(2ms);
    }
    return true;
  }

 private:
  void on_command(const wire_msgs::msg::GripperCommand& c) {
    std::function<void(int)> hook;
    int n = 0;
    {
      std::lock_guard lock(mutex_);
      // A refresh (the executing command re-sent unchanged while it runs) is not a new command.
      if (!c.hold() && count_ > 0 && c.request_id() == pending_id_ &&
          dds::from_msg(c.target()).isApprox(last_target_, 0.0))
        return;
      if (c.hold()) {
        if (holds_++ == 0) {
          first_hold_ns_ = dds::now_ns();
          first_hold_while_moving_ = moving_;
        }
      } else {
        motion_ns_.push_back(dds::now_ns());
      }
      pending_id_ = c.request_id();
      last_target_ = dds::from_msg(c.target());
      due_ = std::chrono::steady_clock::now() + move_time_;
      moving_ = true;
      n = ++count_;
      hook = hook_;
    }
    publish_arm();
    if (hook) hook(n);
  }
  void publish_arm() {
    wire_msgs::msg::ArmState s;
    {
      std::lock_guard lock(mutex_);
      s.header().stamp(dds::to_msg_time(dds::now_ns()));
      s.b(dds::to_msg(b_));
      s.moving(moving_);
      s.last_command_id(last_id_);
      s.status(status_);
      if (report_base_) s.base_world(dds::to_msg(Pose::Identity()));
    }
    arm_.publish(s);
  }
  void run() {
    auto next_wire = std::chrono::steady_clock::now();
    auto next_arm = next_wire;
    std::uint64_t seq = 0;
    while (!quit_) {
      const auto now = std::chrono::steady_clock::now();
      bool arrived = false;
      {
        std::lock_guard lock(mutex_);
        if (moving_ && now >= due_) {
          const auto r = control::model_equilibrium(kWire, load_, last_target_, a_, nullptr);
          if (refuse_) {
            status_ = "refused: out of reach: 0.81 m from the base, the wire allows 0.80 m";
          } else if (r) {
            a_ = *r;
            b_ = last_target_;
            status_ = "ok";
          } else {
            status_ = "no equilibrium";
          }
          last_id_ = pending_id_;
          moving_ = false;
          arrived = true;
        }
      }
      if (arrived || now >= next_arm) {
        publish_arm();
        next_arm = now + 20ms;
      }
      if (now >= next_wire) {
        bool cut = false;
        {
          std::lock_guard lock(mutex_);
          cut = now < wire_back_;
        }
        if (wire_on_ && !cut) {
          wire_msgs::msg::WireState w;
          w.header().stamp(dds::to_msg_time(dds::now_ns()));
          w.a(dds::to_array(a()));
          w.source("test-sim");
          w.seq(++seq);
          wire_.publish(w);
        }
        next_wire = now + 10ms;
      }
      std::this_thread::sleep_for(2ms);
    }
  }

  control::Loading load_;
  bool report_base_ = false;
  std::atomic<bool> refuse_{false};
  mutable std::mutex mutex_;
  Vec6 a_;
  Pose b_ = Pose::Identity();
  Pose last_target_ = Pose::Identity();
  bool moving_ = false;
  std::uint64_t pending_id_ = 0;
  std::uint64_t last_id_ = 0;
  std::string status_ = "ok";
  std::chrono::steady_clock::time_point due_;
  std::chrono::milliseconds move_time_{20};
  std::chrono::steady_clock::time_point wire_back_;  ///< no WireState before this
  std::vector<std::int64_t> motion_ns_;              ///< arrival of each motion command (dds::now_ns)
  std::atomic<int> holds_{0};
  std::atomic<std::int64_t> first_hold_ns_{0};
  std::atomic<bool> first_hold_while_moving_{false};
  std::function<void(int)> hook_;
  std::atomic<int> count_{0};
  std::atomic<bool> wire_on_{true};
  std::atomic<bool> quit_{false};
  dds::Publisher<wire_msgs::msg::ArmStatePubSubType> arm_;
  dds::Publisher<wire_msgs::msg::WireStatePubSubType> wire_;
  dds::Publisher<wire_msgs::msg::EventPubSubType> events_;
  dds::Subscriber<wire_msgs::msg::GripperCommandPubSubType> commands_;
  std::thread thread_;
};

std::shared_ptr<dds::Participant> participant() {
  dds::ParticipantConfig pc;
  pc.domain_id = domain::kArm;
  pc.name = "arm-test-sim";
  std::string error;
  auto p = dds::Participant::create(pc, &error);
  if (!p) throw std::runtime_error(error);
  return p;
}

std::string write_config(const std::string& arm_section) {
  const std::string path = temp_dir("arm") + "/arm.yaml";
  // The rig's wire states are exact (no noise, no bias): the fusion is told the sensor does not
  // drift, so its stop rule is the plain ε these tests check.
  std::ofstream(path) << "dds:\n  domain_id: " << domain::kArm << "\nftwire-arm:\n"
                      << arm_section << "  fusion: {track_bias: false}\n";
  return path;
}

/// The service, the simulator and a client, all matched.
struct Rig {
  explicit Rig(const std::string& arm_section = "  stale_timeout: 0.5\n", control::Loading load = {},
               bool report_base = false, bool wire_on = true)
      : p(participant()),
        sim(p, load, report_base, wire_on),
        arm({binary("ftwire-arm"), "--config", write_config(arm_section)}),
        client(p, dds::topics::kTaskRequest, dds::topics::kTaskStatus, "arm-test", dds::Role::kCommand) {}
  /// Our endpoints matched ftwire-arm's, and a moment for its side to match ours (its status
  /// writer must know our reader, or the first, volatile statuses are not delivered).
  bool ready() {
    if (!client.wait_for_peer(15s)) return false;
    std::this_thread::sleep_for(500ms);
    return true;
  }
  std::shared_ptr<dds::Participant> p;
  Sim sim;
  ChildProcess arm;
  Requester client;
};

wire_msgs::msg::TaskRequest goto_request(const Vec6& goal) {
  wire_msgs::msg::TaskRequest r;
  r.kind(C::GOTO);
  r.goal_wrench(dds::to_array(goal));
  return r;
}

bool terminal(const wire_msgs::msg::TaskStatus& s) {
  return s.state() == S::SUCCEEDED || s.state() == S::STOPPED || s.state() == S::FAILED ||
         s.state() == S::REJECTED;
}

/// Runs a request to its terminal status, recording every status.
std::optional<wire_msgs::msg::TaskStatus> run(Requester& client, const wire_msgs::msg::TaskRequest& r,
                                              std::vector<wire_msgs::msg::TaskStatus>* seen = nullptr,
                                              std::chrono::milliseconds timeout = 40s) {
  std::mutex m;
  return client.call(r, timeout, terminal, [&](const wire_msgs::msg::TaskStatus& s) {
    std::lock_guard lock(m);
    if (seen != nullptr) seen->push_back(s);
  });
}

TEST(ArmService, GotoReachesTheGoalThenStopsOnSigterm) {
  Rig rig;
  ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
  std::vector<wire_msgs::msg::TaskStatus> seen;
  const auto t0 = std::chrono::steady_clock::now();
  const auto done = run(rig.client, goto_request(kGoal), &seen);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::SUCCEEDED) << done->reason();
  EXPECT_LT(done->error(), 0.02);
  EXPECT_EQ(done->client(), rig.client.client());
  EXPECT_LT(rod::distance(kWire, rig.sim.a(), kGoal), 0.02) << "the simulated wire is at the goal";
  EXPECT_GT(done->step(), 3u);
  EXPECT_EQ(static_cast<int>(done->step()), rig.sim.commands());
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen.front().state(), S::ACCEPTED);
  int running = 0;
  for (const auto& s : seen) running += s.state() == S::RUNNING ? 1 : 0;
  EXPECT_GE(running, 3);
  std::printf("[ measured ] DDS goal reach: %u steps, %.2f s, final error %.4f\n", done->step(), seconds,
              done->error());

  // A bad request is rejected with the reason, nothing moves.
  const int before = rig.sim.commands();
  const auto bad = run(rig.client, goto_request(Vec6::Constant(NAN)));
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->state(), S::REJECTED);
  EXPECT_NE(bad->reason().find("not finite"), std::string::npos) << bad->reason();
  auto neg = goto_request(kStart);
  neg.gain(-0.5);
  const auto bad_gain = run(rig.client, neg);
  ASSERT_TRUE(bad_gain);
  EXPECT_EQ(bad_gain->state(), S::REJECTED);
  EXPECT_NE(bad_gain->reason().find("gain"), std::string::npos) << bad_gain->reason();
  EXPECT_EQ(rig.sim.commands(), before);

  rig.arm.signal(SIGTERM);
  EXPECT_EQ(rig.arm.wait(10s), 0) << rig.arm.stderr_text();
}

/// A heavy wire (the 2 mm wire with 20× its weight, so that the weightless J is far off): with
/// `model: loaded` the arm reaches the goal on the loaded plant; without the base gripper's
/// orientation in ArmState it rejects the task instead of guessing the gravity direction.
TEST(ArmService, LoadedModelReachesTheGoalOnAHeavyWireAndNeedsTheBaseOrientation) {
  const control::Loading load{0.5, geometry::Vec3(0.0, 0.0, -9.80665)};
  const std::string section = "  model: loaded\n  line_density_kg_m: 0.5\n";
  {
    Rig rig(section, load, false);
    ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
    const auto done = run(rig.client, goto_request(kGoal));
    ASSERT_TRUE(done) << rig.arm.stderr_text();
    EXPECT_EQ(done->state(), S::REJECTED);
    EXPECT_NE(done->reason().find("base gripper's orientation"), std::string::npos) << done->reason();
    EXPECT_EQ(rig.sim.commands(), 0);
  }
  Rig rig(section, load, true);
  ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
  const auto done = run(rig.client, goto_request(kGoal));
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::SUCCEEDED) << done->reason();
  EXPECT_LT(rod::distance(kWire, rig.sim.a(), kGoal), 0.02) << "the heavy wire is at the goal";
  std::printf("[ measured ] DDS goal reach on a heavy wire, loaded model: %u steps\n", done->step());
}

TEST(ArmService, CollisionEventMidTaskStopsAndHolds) {
  Rig rig;
  ASSERT_TRUE(rig.ready());
  rig.sim.on_command_count([&](int n) {
    if (n == 3) rig.sim.collision();
  });
  const auto done = run(rig.client, goto_request(kGoal));
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::STOPPED);
  EXPECT_EQ(done->reason().rfind("collision", 0), 0u) << done->reason();
  EXPECT_NE(done->reason().find("table"), std::string::npos) << done->reason();
  ASSERT_TRUE(rig.sim.wait_for_commands(4, 2s));
  std::this_thread::sleep_for(100ms);
  EXPECT_LE(rig.sim.commands(), 5) << "no further steps after the collision";
  // The last command holds the pose the arm was at.
  EXPECT_LT((rig.sim.last_target().matrix() - rig.sim.b().matrix()).norm(), 1e-9);
  EXPECT_GT(rod::distance(kWire, rig.sim.a(), kGoal), 0.1);
}

TEST(ArmService, RefusedCommandStops) {
  Rig rig;
  ASSERT_TRUE(rig.ready());
  rig.sim.on_command_count([&](int n) {
    if (n == 3) rig.sim.refuse(true);
  });
  const auto done = run(rig.client, goto_request(kGoal));
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::FAILED);
  EXPECT_EQ(done->reason().rfind("driver", 0), 0u) << done->reason();
  EXPECT_NE(done->reason().find("out of reach"), std::string::npos) << done->reason();
  std::this_thread::sleep_for(100ms);
  EXPECT_LE(rig.sim.commands(), 4) << "no further steps after the refusal (the hold is one command)";
  // A task after the refusal is not stopped by the old refused status.
  rig.sim.refuse(false);
  const auto again = run(rig.client, goto_request(kGoal));
  ASSERT_TRUE(again) << rig.arm.stderr_text();
  EXPECT_EQ(again->state(), S::SUCCEEDED) << again->reason();
}

TEST(ArmService, StaleWireStateStops) {
  Rig rig("  stale_timeout: 0.4\n");
  ASSERT_TRUE(rig.ready());
  std::atomic<std::int64_t> cut_ns{0};
  rig.sim.on_command_count([&](int n) {
    if (n == 3) {
      rig.sim.publish_wire(false);
      cut_ns = dds::now_ns();
    }
  });
  const auto done = run(rig.client, goto_request(kGoal));
  const std::int64_t end_ns = dds::now_ns();
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::STOPPED);
  EXPECT_EQ(done->reason().rfind("stale", 0), 0u) << done->reason();
  ASSERT_GT(cut_ns.load(), 0);
  const double after = static_cast<double>(end_ns - cut_ns.load()) * 1e-9;
  EXPECT_GT(after, 0.3);
  EXPECT_LT(after, 2.0) << "stopped within the timeout plus latency";
}

/// A gap in the wire states while a command executes (a loaded machine, a lost burst, a killed
/// ftwire-sensing): the arm holds within feedback_deadline. When valid states come back within
/// stale_timeout the task goes on from where the arm stopped and succeeds; when they do not, it
/// stops stale and no motion command follows the gap.
TEST(ArmService, FeedbackGapWhileMovingHoldsAtTheDeadlineAndResumesWhenItCloses) {
  Rig rig("  stale_timeout: 0.5\n  feedback_deadline: 0.06\n");
  rig.sim.set_move_time(300ms);  // a motion long enough for the deadline to fall inside it
  ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
  std::atomic<std::int64_t> cut_ns{0};
  rig.sim.on_command_count([&](int n) {
    if (n == 2 && cut_ns.load() == 0) {
      cut_ns = dds::now_ns();
      rig.sim.cut_wire_for(200ms);  // > the deadline, < stale_timeout
    }
  });
  const auto done = run(rig.client, goto_request(kGoal), nullptr, 60s);
  ASSERT_TRUE(done) << rig.arm.stderr_text();
  EXPECT_EQ(done->state(), S::SUCCEEDED) << done->reason();
  EXPECT_LT(rod::distance(kWire, rig.sim.a(), kGoal), 0.02);
  ASSERT_GE(rig.sim.holds(), 1) << "the gap must hold the arm";
  EXPECT_TRUE(rig.sim.first_hold_while_moving()) << "held mid-motion, not after it";
  const double hold_after_s = static_cast<double>(rig.sim.first_hold_ns() - cut_ns.load()) * 1e-9;
  EXPECT_GT(hold_after_s, 0.04) << "not before the deadline (the last state came ≤ 10 ms before the cut)";
  EXPECT_LT(hold_after_s, 0.2) << "within the deadline plus latency, before the stream came back";
  std::printf(
      "[ measured ] feedback gap of 200 ms mid-motion: hold %.0f ms after the cut, task resumed, %u steps\n",
      hold_after_s * 1e3, done->step());

  // The same gap that does not close: STOPPED stale at stale_timeout, the hold named, and no
  // motion command after the cut.
  std::atomic<std::int64_t> cut2_ns{0};
  const int before = rig.sim.commands();
  const int holds_before = rig.sim.holds();
  rig.sim.on_command_count([&](int n) {
    if (n == before + 2 && cut2_ns.load() == 0) {
      cut2_ns = dds::now_ns();
      rig.sim.cut_wire_for(60s);
    }
  });
  const auto stopped = run(rig.client, goto_request(kStart), nullptr, 60s);
  ASSERT_TRUE(stopped) << rig.arm.stderr_text();
  EXPECT_EQ(stopped->state(), S::STOPPED) << stopped->reason();
  EXPECT_EQ(stopped->reason().rfind("stale: held after no valid wire state for", 0), 0u) << stopped->reason();
  EXPECT_NE(stopped->reason().find("timeout 0.50 s"), std::string::npos) << stopped->reason();
  EXPECT_GT(rig.sim.holds(), holds_before);
  ASSERT_GT(cut2_ns.load(), 0);
  EXPECT_EQ(rig.sim.motions_after(cut2_ns.load()), 0) << "a motion command after the feedback stopped";
}

TEST(ArmService, FreshStartWaitsForTheFirstWireState) {
  // ftwire-arm has never received a WireState (just restarted, its reader not matched yet): a
  // request waits for the stream up to start_timeout instead of stopping stale after 0.3 s.
  {
    Rig rig("  stale_timeout: 0.3\n  start_timeout: 5\n", {}, false, false);
    ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
    std::thread later([&] {
      std::this_thread::sleep_for(1500ms);
      rig.sim.publish_wire(true);
    });
    const auto t0 = std::chrono::steady_clock::now();
    const auto done = run(rig.client, goto_request(kGoal));
    later.join();
    ASSERT_TRUE(done) << rig.arm.stderr_text();
    EXPECT_EQ(done->state(), S::SUCCEEDED) << done->reason();
    EXPECT_GT(std::chrono::steady_clock::now() - t0, 1400ms) << "it cannot have started before the stream";
  }
  // No WireState at all: STOPPED stale once start_timeout has passed, and nothing moved.
  {
    Rig rig("  stale_timeout: 0.3\n  start_timeout: 1.2\n", {}, false, false);
    ASSERT_TRUE(rig.ready()) << rig.arm.stderr_text();
    const Pose b0 = rig.sim.b();
    const auto t0 = std::chrono::steady_clock::now();
    const auto done = run(rig.client, goto_request(kGoal));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(done) << rig.arm.stderr_text();
    EXPECT_EQ(done->state(), S::STOPPED);
    EXPECT_NE(done->reason().find("stale: no wire state received within 1.20 s"), std::string::npos)
        << done->reason();
    EXPECT_GT(seconds, 1.1);
    EXPECT_LT(seconds, 4.0);
    EXPECT_LE(rig.sim.commands(), 1) << "at most the stop's hold was sent";
    EXPECT_TRUE(rig.sim.b().isApprox(b0, 1e-12)) << "nothing moved";
  }
}

TEST(ArmService, StopRequestHaltsAtOnce) {
  Rig rig;
  ASSERT_TRUE(rig.ready());
  Requester stopper(rig.p, dds::topics::kTaskRequest, dds::topics::kTaskStatus, "arm-test-stop",
                    dds::Role::kCommand);
  ASSERT_TRUE(stopper.wait_for_peer(15s));
  std::this_thread::sleep_for(500ms);
  std::vector<wire_msgs::msg::TaskStatus> seen;
  auto task = std::async(std::launch::async, [&] { return run(rig.client, goto_request(kGoal), &seen); });
  ASSERT_TRUE(rig.sim.wait_for_commands(3, 20s)) << rig.arm.stderr_text();
  const auto t_stop = std::chrono::steady_clock::now();
  wire_msgs::msg::TaskRequest stop;
  stop.kind(C::STOP);
  const auto stop_reply = stopper.call(stop, 5s, terminal);
  ASSERT_EQ(task.wait_for(5s), std::future_status::ready);
  const auto done = task.get();
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_stop).count();
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state(), S::STOPPED);
  EXPECT_EQ(done->reason().rfind("stop", 0), 0u) << done->reason();
  ASSERT_TRUE(stop_reply);
  EXPECT_EQ(stop_reply->state(), S::SUCCEEDED) << stop_reply->reason();
  EXPECT_LT(latency, 1.0);
  std::this_thread::sleep_for(100ms);  // the hold travels on another topic than the status
  const int n = rig.sim.commands();
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(rig.sim.commands(), n) << "nothing is sent after the hold";
  EXPECT_LT((rig.sim.last_target().matrix() - rig.sim.b().matrix()).norm(), 1e-9) << "the last command holds";
  std::printf("[ measured ] STOP to STOPPED: %.0f ms\n", latency * 1e3);
}

TEST(ArmService, BadConfigurationIsOneLineAndExitCode2) {
  for (const std::string section :
       {"  gain: -1\n", "  prediction: magic\n", "  gian: 0.3\n", "  model: heavy\n", "  model: loaded\n",
        "  gravity_world: [0, 0, 1e9]\n", "  workspace_min: [0, 0, 0]\n  workspace_max: [0, 1, 1]\n"}) {
    ChildProcess p({binary("ftwire-arm"), "--config", write_config(section)});
    const auto rc = p.wait(20s);
    ASSERT_TRUE(rc) << section;
    EXPECT_EQ(*rc, 2) << section;
    const std::string err = p.stderr_text();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("ftwire-arm."), std::string::npos) << err;
  }
}

std::string csv(const Vec6& a) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 6; ++i) s << (i > 0 ? "," : "") << a(i);
  return s.str();
}

TEST(ArmService, CliGotoTrackAndStop) {
  if (!std::ifstream(binary("ftwire")).good()) GTEST_SKIP() << "ftwire CLI not built";
  Rig rig;
  ASSERT_TRUE(rig.ready());
  const std::string dom = std::to_string(domain::kArm);
  const Vec6 mid = 0.5 * (kStart + kGoal);
  {
    ChildProcess cli({binary("ftwire"), "goto", "--wrench", csv(mid), "--domain", dom});
    ASSERT_EQ(cli.wait(40s), 0) << cli.stdout_text() << cli.stderr_text();
    EXPECT_NE(cli.stdout_text().find("running"), std::string::npos) << cli.stdout_text();
    EXPECT_NE(cli.stdout_text().find("succeeded: error"), std::string::npos) << cli.stdout_text();
    EXPECT_LT(rod::distance(kWire, rig.sim.a(), mid), 0.02);
  }
  {
    const std::string plan = temp_dir("arm-plan") + "/plan.json";
    std::ofstream out(plan);
    out << "{\"waypoints\":[";
    for (int k = 1; k <= 3; ++k) {
      const Vec6 a = mid + (k / 3.0) * (kGoal - mid);
      out << (k > 1 ? "," : "") << "{\"a\":[" << csv(a) << "]}";
    }
    out << "]}";
    out.close();
    ChildProcess cli({binary("ftwire"), "track", "--plan", plan, "--domain", dom});
    ASSERT_EQ(cli.wait(40s), 0) << cli.stdout_text() << cli.stderr_text();
    EXPECT_LT(rod::distance(kWire, rig.sim.a(), kGoal), 0.02);
  }
  {
    ChildProcess cli({binary("ftwire"), "goto", "--wrench", "nan,0,0,0,0,0", "--domain", dom});
    EXPECT_EQ(cli.wait(20s), 2) << cli.stderr_text();
    ChildProcess bad_plan({binary("ftwire"), "track", "--plan", "/nonexistent.json", "--domain", dom});
    EXPECT_EQ(bad_plan.wait(20s), 2) << bad_plan.stderr_text();
    ChildProcess neg({binary("ftwire"), "goto", "--wrench", csv(kGoal), "--gain", "-1", "--domain", dom});
    EXPECT_EQ(neg.wait(20s), 1) << neg.stderr_text();
    EXPECT_NE(neg.stderr_text().find("rejected"), std::string::npos) << neg.stderr_text();
  }
  {
    ChildProcess cli({binary("ftwire"), "stop", "--domain", dom});
    EXPECT_EQ(cli.wait(20s), 0) << cli.stdout_text() << cli.stderr_text();
    EXPECT_NE(cli.stdout_text().find("halted"), std::string::npos) << cli.stdout_text();
  }
}

}  // namespace
}  // namespace ftwire::test
