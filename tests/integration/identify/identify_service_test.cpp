/// ftwire-identify in a real process over real DDS. This process plays the simulator and the
/// sensing service (gravity-free, noise-free): a thread publishes ArmState and WireState at
/// 100 Hz from a "world" whose wire states come from rod::forward with known true parameters
/// (CVODE, the estimator uses the fixed-step model). The test moves b through rest poses and
/// checks convergence, the latched topic, persistence across a restart, `reset`, `status`, the
/// rejection of flagged / NaN states and of degenerate data, bad configuration, and the
/// `ftwire identify --excite` CLI against a simulated arm that executes GripperCommands.
#include <gtest/gtest.h>
#include <signal.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <Eigen/LU>
#include <atomic>
#include <filesystem>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;
namespace msg = wire_msgs::msg;
using ParamsSub = dds::Subscriber<msg::WireParamsPubSubType>;

constexpr int kDomain = domain::kIdentify;

/// Nitinol 2 mm, 0.82 m (DESIGN.md §5): the truth of the simulated wire.
rod::WireParams truth() {
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  return p;
}

rod::ForwardResult reference(const Vec6& a) {
  rod::ForwardOptions o;
  o.integrator = rod::Integrator::kCvode;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.points = 20;
  o.self_intersection = false;
  return rod::forward(truth(), a, o);
}

/// A random walk of n stable wire states (normalised step 0.6) and their tip poses.
std::vector<std::pair<Vec6, Pose>> rest_poses(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto p = truth();
  Vec6 hat = (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished();
  std::vector<std::pair<Vec6, Pose>> out;
  while (static_cast<int>(out.size()) < n) {
    Vec6 next = hat;
    for (int i = 0; i < 6; ++i) next(i) += 0.6 * normal(gen);
    const Vec6 a = rod::denormalise(p, next);
    const auto r = reference(a);
    if (!r.ok || !r.stable || r.singular) continue;
    out.emplace_back(a, r.tip);
    hat = next;
  }
  return out;
}

/// What the simulated world publishes (at 100 Hz while enabled).
struct World {
  std::mutex mutex;
  bool enabled = false;
  Pose b = Pose::Identity();
  Vec6 a = Vec6::Zero();
  bool moving = true;
  std::uint64_t last_command_id = 0;
  /// Every `corrupt_every`-th state is replaced by a flagged garbage or a NaN state (0 = never).
  int corrupt_every = 0;
  bool only_corrupt = false;
};

class IdentifyService : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    participant_ = make_participant(kDomain, "identify-test", &error);
    ASSERT_TRUE(participant_) << error;
    states_ = std::make_unique<dds::Publisher<msg::WireStatePubSubType>>(
        participant_, dds::topics::kWireState, dds::Role::kSensorStream);
    arm_ = std::make_unique<dds::Publisher<msg::ArmStatePubSubType>>(participant_, dds::topics::kArmState,
                                                                     dds::Role::kSensorStream);
    requester_ = std::make_unique<dds::Requester<msg::ServiceCommandPubSubType, msg::ServiceReplyPubSubType>>(
        participant_, dds::topics::kServiceCommand, dds::topics::kServiceReply, "identify-test");
    dir_ = temp_dir("identify");
    state_file_ = dir_ + "/state.json";
    std::filesystem::remove(state_file_);
    sim_ = std::thread([this] { simulate(); });
  }
  void TearDown() override {
    stop_sim_ = true;
    if (sim_.joinable()) sim_.join();
    if (service_) {
      const int rc = service_->terminate();
      EXPECT_EQ(rc, 0) << "SIGTERM must give exit 0\n" << service_->stderr_text();
    }
  }

  std::string config_text() const {
    return "dds:\n  domain_id: " + std::to_string(kDomain) +
           "\nftwire-identify:\n  state_file: " + state_file_ +
           "\n  sampling:\n    settle_s: 0.2\n    window_s: 0.1\n  estimator:\n    seed: 3\n";
  }

  void start_service() {
    const std::string path = write_config("identify", config_text());
    service_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-identify"), "--config", path});
    ASSERT_TRUE(states_->wait_for_readers(1, 20s)) << "service's wire state reader not matched\n"
                                                   << service_->stderr_text();
    ASSERT_TRUE(arm_->wait_for_readers(1, 20s)) << "service's arm state reader not matched";
    ASSERT_TRUE(requester_->wait_for_peer(20s)) << "service's command reader / reply writer not matched";
  }

  void stop_service() {
    ASSERT_TRUE(service_);
    const int rc = service_->terminate();
    EXPECT_EQ(rc, 0) << service_->stderr_text();
    service_.reset();
  }

  /// Sends a command (re-sent on timeout: the first may be lost while discovery settles).
  std::optional<msg::ServiceReply> command(const std::string& verb,
                                           const std::string& target = "ftwire-identify") {
    for (int attempt = 0; attempt < 3; ++attempt) {
      msg::ServiceCommand c;
      c.target(target);
      c.verb(verb);
      if (auto r = requester_->call(c, 3s)) return r;
    }
    return std::nullopt;
  }
  nlohmann::json status() {
    const auto r = command("status");
    EXPECT_TRUE(r && r->ok());
    return r ? nlohmann::json::parse(r->message()) : nlohmann::json();
  }

  void set_world(const Pose& b, const Vec6& a, bool moving) {
    std::lock_guard lock(world_.mutex);
    world_.enabled = true;
    world_.b = b;
    world_.a = a;
    world_.moving = moving;
  }
  void pause_world() {
    std::lock_guard lock(world_.mutex);
    world_.enabled = false;
  }
  /// One "move then rest" episode: moving for 150 ms (states along the way), then at rest.
  void visit(const Pose& b, const Vec6& a, std::chrono::milliseconds rest = 600ms) {
    Vec6 from;
    {
      std::lock_guard lock(world_.mutex);
      from = world_.a;
    }
    for (int k = 1; k <= 3; ++k) {
      set_world(b, from + (a - from) * (k / 3.0) + Vec6::Constant(0.01), true);
      std::this_thread::sleep_for(50ms);
    }
    set_world(b, a, false);
    std::this_thread::sleep_for(rest);
  }

  void simulate() {
    std::uint64_t seq = 0;
    while (!stop_sim_) {
      World w;
      {
        std::lock_guard lock(world_.mutex);
        w.enabled = world_.enabled;
        w.b = world_.b;
        w.a = world_.a;
        w.moving = world_.moving;
        w.last_command_id = world_.last_command_id;
        w.corrupt_every = world_.corrupt_every;
        w.only_corrupt = world_.only_corrupt;
      }
      if (w.enabled) {
        msg::ArmState as;
        as.header().stamp(dds::to_msg_time(dds::now_ns()));
        as.b(dds::to_msg(w.b));
        as.moving(w.moving);
        as.last_command_id(w.last_command_id);
        as.status("ok");
        arm_->publish(as);
        msg::WireState s;
        s.header().stamp(dds::to_msg_time(dds::now_ns()));
        s.header().frame_id("base_wire");
        s.source("test");
        s.seq(++seq);
        Vec6 a = w.a;
        std::uint32_t flags = 0;
        if (w.only_corrupt ||
            (w.corrupt_every > 0 && seq % static_cast<std::uint64_t>(w.corrupt_every) == 0)) {
          if (seq % 2 == 0) {
            a = Vec6::Constant(5.0);  // garbage that a flag marks as unusable
            flags = msg::WireState_Constants::FLAG_SPIKE;
          } else {
            a(2) = std::numeric_limits<double>::quiet_NaN();
          }
        }
        s.a(dds::to_array(a));
        s.flags(flags);
        states_->publish(s);
      }
      std::this_thread::sleep_for(10ms);
    }
  }

  static void expect_close(const msg::WireParams& p, double tol) {
    const auto t = truth();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.c()[i] / t.c(i), 1.0, tol) << "c" << i + 1;
    EXPECT_NEAR(p.length() / t.L, 1.0, tol) << "L";
  }

  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Publisher<msg::WireStatePubSubType>> states_;
  std::unique_ptr<dds::Publisher<msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Requester<msg::ServiceCommandPubSubType, msg::ServiceReplyPubSubType>> requester_;
  std::unique_ptr<ChildProcess> service_;
  std::string dir_;
  std::string state_file_;
  World world_;
  std::atomic<bool> stop_sim_{false};
  std::thread sim_;
};

TEST_F(IdentifyService, BadConfigurationExits2WithOneLine) {
  const std::vector<std::string> bad = {
      "ftwire-identify:\n  bogus: 1\n",
      "ftwire-identify:\n  sampling:\n    mode: sometimes\n",
      "ftwire-identify:\n  sampling:\n    settle_s: -1\n",
      "ftwire-identify:\n  estimator:\n    bounds:\n      L_min: 2.0\n      L_max: 1.0\n",
      "ftwire-identify:\n  estimator:\n    file: /nonexistent/estimator.json\n",
  };
  for (const auto& text : bad) {
    const auto path =
        write_config("identify-bad", "dds:\n  domain_id: " + std::to_string(kDomain) + "\n" + text);
    const auto [rc, err] = run_to_exit({binary("ftwire-identify"), "--config", path});
    EXPECT_EQ(rc, 2) << text << err;
    EXPECT_EQ(count_lines(err), 1) << text << err;
    EXPECT_NE(err.find("ftwire-identify"), std::string::npos) << err;
  }
}

TEST_F(IdentifyService, ConvergesPersistsAcrossRestartAndResets) {
  ASSERT_NO_FATAL_FAILURE(start_service());
  ParamsSub params(participant_, dds::topics::kParams, dds::Role::kLatched);
  const auto poses = rest_poses(10, 42);

  // 1. A rest period with only flagged or NaN wire states gives no sample.
  {
    std::lock_guard lock(world_.mutex);
    world_.only_corrupt = true;
  }
  visit(poses[0].second, poses[0].first, 800ms);
  auto st = status();
  EXPECT_EQ(st["samples_taken"].get<int>(), 0) << st.dump();
  EXPECT_GT(st["rejected_flagged"].get<int>(), 10) << st.dump();
  EXPECT_GT(st["rejected_nonfinite"].get<int>(), 10) << st.dump();
  EXPECT_EQ(params.received(), 0U);
  pause_world();
  {
    std::lock_guard lock(world_.mutex);
    world_.only_corrupt = false;
    world_.corrupt_every = 3;  // from now on a third of the states are flagged or NaN
  }

  // 2. Rest poses until a converged estimate arrives.
  std::optional<msg::WireParams> converged;
  int visited = 0;
  for (const auto& [a, b] : poses) {
    visit(b, a);
    ++visited;
    for (auto& p : params.take_all()) {
      if (p.converged()) converged = p;
    }
    if (converged) break;
  }
  pause_world();
  wait_until(
      [&] {
        for (auto& p : params.take_all()) {
          if (p.converged()) converged = p;
        }
        return converged.has_value();
      },
      30s);
  ASSERT_TRUE(converged) << "no converged WireParams after " << visited << " poses\n"
                         << service_->stderr_text();
  expect_close(*converged, 0.01);
  EXPECT_LE(converged->samples(), static_cast<std::uint32_t>(visited));
  EXPECT_NE(converged->method().find("samples="), std::string::npos) << converged->method();
  EXPECT_NE(converged->method().find("cost="), std::string::npos) << converged->method();
  std::this_thread::sleep_for(1s);  // let any queued update finish
  auto last = params.latest();
  ASSERT_TRUE(last);
  st = status();
  EXPECT_EQ(st["status"].get<std::string>(), "ok") << st.dump();
  EXPECT_EQ(st["samples"].get<int>(), visited) << st.dump();
  EXPECT_EQ(st["samples"].get<std::uint32_t>(), last->samples()) << st.dump();
  std::cout << "converged after " << visited << " rest poses: " << converged->method() << "\n";

  // 3. A late-joining reader gets the current estimate at once.
  {
    ParamsSub late(participant_, dds::topics::kParams, dds::Role::kLatched);
    ASSERT_TRUE(late.wait_for_count(1, 5s));
    EXPECT_EQ(late.latest()->c(), last->c());
    EXPECT_EQ(late.latest()->length(), last->length());
  }

  // 4. Restart: the persisted estimate is republished before any new sample.
  ASSERT_NO_FATAL_FAILURE(stop_service());
  ASSERT_TRUE(std::filesystem::exists(state_file_));
  const std::int64_t restart_ns = dds::now_ns();
  ASSERT_NO_FATAL_FAILURE(start_service());
  {
    ParamsSub after(participant_, dds::topics::kParams, dds::Role::kLatched);
    ASSERT_TRUE(after.wait_for_count(1, 5s)) << service_->stderr_text();
    const auto p = *after.latest();
    EXPECT_GE(dds::from_msg_time(p.header().stamp()), restart_ns) << "must come from the restarted process";
    EXPECT_EQ(p.c(), last->c());
    EXPECT_EQ(p.length(), last->length());
    EXPECT_EQ(p.samples(), last->samples());
    EXPECT_EQ(p.converged(), last->converged());
  }
  st = status();
  EXPECT_EQ(st["samples"].get<int>(), visited) << st.dump();
  EXPECT_EQ(st["samples_taken"].get<int>(), 0) << st.dump();

  // 4b. A hold survives a crash with the estimate it froze: SIGKILL, restart, still held, a rest
  // pose passes without a sample; `resume` lifts it and removes the marker.
  auto held = command("hold");
  ASSERT_TRUE(held);
  EXPECT_TRUE(held->ok()) << held->message();
  auto marker = state_file_;
  marker += ".held";
  EXPECT_TRUE(std::filesystem::exists(marker));
  service_->signal(SIGKILL);
  service_->wait(10s);
  ASSERT_NO_FATAL_FAILURE(start_service());
  st = status();
  EXPECT_TRUE(st["held"].get<bool>()) << "a restart must keep the hold: " << st.dump();
  visit(poses[0].second, poses[0].first);
  pause_world();
  st = status();
  EXPECT_EQ(st["samples"].get<int>(), visited) << st.dump();
  EXPECT_GT(st["held_states"].get<int>(), 0) << st.dump();
  held = command("resume");
  ASSERT_TRUE(held);
  EXPECT_TRUE(held->ok()) << held->message();
  EXPECT_FALSE(std::filesystem::exists(marker)) << "resume lifts the persisted hold";

  // 5. `reset` clears the estimate, the latched value and the state file.
  const auto r = command("reset", "*");
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->ok()) << r->message();
  EXPECT_EQ(r->service(), "ftwire-identify");
  EXPECT_FALSE(std::filesystem::exists(state_file_));
  st = status();
  EXPECT_EQ(st["samples"].get<int>(), 0) << st.dump();
  EXPECT_EQ(st["status"].get<std::string>(), "no_update") << st.dump();
  {
    ParamsSub fresh(participant_, dds::topics::kParams, dds::Role::kLatched);
    EXPECT_FALSE(fresh.wait_for_count(1, 2s)) << "reset must drop the latched estimate";
  }
  const auto unknown = command("fly");
  ASSERT_TRUE(unknown);
  EXPECT_FALSE(unknown->ok());

  // 5b. `hold`: rest periods pass without a sample until `resume` (then sampling goes on).
  held = command("hold");
  ASSERT_TRUE(held);
  EXPECT_TRUE(held->ok()) << held->message();
  for (int k = 0; k < 2; ++k)
    visit(poses[static_cast<std::size_t>(k)].second, poses[static_cast<std::size_t>(k)].first);
  pause_world();
  st = status();
  EXPECT_TRUE(st["held"].get<bool>()) << st.dump();
  EXPECT_EQ(st["samples"].get<int>(), 0) << st.dump();
  EXPECT_GT(st["held_states"].get<int>(), 0) << st.dump();
  held = command("resume");
  ASSERT_TRUE(held);
  EXPECT_TRUE(held->ok()) << held->message();
  EXPECT_FALSE(status()["held"].get<bool>());

  // 6. Degenerate data (every sample at one pose): a status, never a WireParams.
  ParamsSub watch(participant_, dds::topics::kParams, dds::Role::kLatched);
  for (int k = 0; k < 4; ++k) visit(poses[1].second, poses[1].first, 500ms);
  pause_world();
  ASSERT_TRUE(wait_until(
      [&] {
        st = status();
        return st["samples"].get<int>() >= 3 && st["status"] == "single_pose";
      },
      10s))
      << st.dump();
  EXPECT_NE(st["last_error"].get<std::string>().find("single_pose"), std::string::npos) << st.dump();
  EXPECT_EQ(watch.received(), 0U) << "no estimate may be published from degenerate data";

  // 7. Without its estimate a hold marker is dropped: a fresh start (state file deleted, as
  // `ftwire experiment` does) must identify, not stay held.
  held = command("hold");
  ASSERT_TRUE(held && held->ok());
  ASSERT_TRUE(std::filesystem::exists(marker));
  ASSERT_NO_FATAL_FAILURE(stop_service());
  std::filesystem::remove(state_file_);
  ASSERT_NO_FATAL_FAILURE(start_service());
  EXPECT_FALSE(status()["held"].get<bool>()) << "a fresh start must not stay held";
  EXPECT_FALSE(std::filesystem::exists(marker));
}

/// Simulated arm for the CLI: executes GripperCommands (moving for 100 ms, then at rest at the
/// target with last_command_id set) and solves the truth model for the wire state at the target.
TEST_F(IdentifyService, ExciteCommandsTheArmAndReportsTheEstimate) {
  ASSERT_NO_FATAL_FAILURE(start_service());
  const auto start = rest_poses(1, 7).front();
  set_world(start.second, start.first, false);
  std::mutex commands_mutex;
  std::vector<Pose> commanded;
  std::atomic<int> unstable{0};
  dds::Subscriber<msg::GripperCommandPubSubType> commands(
      participant_, dds::topics::kGripperCommand, dds::Role::kCommand,
      [&](const msg::GripperCommand& c, const dds::SampleMeta&) {
        {
          std::lock_guard lock(world_.mutex);
          if (c.request_id() == world_.last_command_id) return;  // a re-send
        }
        const Pose target = dds::from_msg(c.target());
        Vec6 a;
        {
          std::lock_guard lock(world_.mutex);
          a = world_.a;
          world_.moving = true;
        }
        // Newton on the truth model: a ← a + J⁻¹ log(Γ(a)⁻¹ b_target).
        for (int k = 0; k < 8; ++k) {
          const auto r = reference(a);
          if (!r.ok) break;
          a +=
              Eigen::FullPivLU<geometry::Mat6>(r.jacobian).solve(geometry::log_se3(r.tip.inverse() * target));
        }
        const auto r = reference(a);
        if (!r.ok || !r.stable) unstable.fetch_add(1);
        {
          std::lock_guard lock(commands_mutex);
          commanded.push_back(target);
        }
        std::this_thread::sleep_for(100ms);
        std::lock_guard lock(world_.mutex);
        world_.b = target;
        world_.a = a;
        world_.moving = false;
        world_.last_command_id = c.request_id();
      });
  ChildProcess cli({binary("ftwire"), "identify", "--excite", "--domain", std::to_string(kDomain), "--seed",
                    "5", "--poses", "8", "--dwell", "0.6", "--timeout", "30"});
  const auto rc = cli.wait(80s);
  ASSERT_TRUE(rc) << "ftwire identify --excite did not finish\n" << cli.stderr_text();
  EXPECT_EQ(*rc, 0) << cli.stdout_text() << cli.stderr_text() << service_->stderr_text();
  const auto j = nlohmann::json::parse(cli.stdout_text());
  std::cout << "excite: " << j.dump() << "\n";
  ASSERT_EQ(j["status"].get<std::string>(), "ok") << j.dump();
  EXPECT_TRUE(j["converged"].get<bool>());
  const auto t = truth();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["c"][i].get<double>() / t.c(i), 1.0, 0.01) << j.dump();
  EXPECT_NEAR(j["L"].get<double>() / t.L, 1.0, 0.01) << j.dump();
  EXPECT_EQ(unstable.load(), 0) << "every commanded pose must be stable under the true parameters";
  std::lock_guard lock(commands_mutex);
  EXPECT_GE(commanded.size(), 3U);
  for (const auto& b : commanded) {
    EXPECT_LE((b.translation() - start.second.translation()).norm(),
              0.06 + 1e-9);  // --max-translation default
  }
}

}  // namespace
}  // namespace ftwire::test
