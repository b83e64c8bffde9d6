/// ftwire-sensing in a real process over real DDS. This process plays the simulator: it
/// publishes raw wrenches (sensor frame) and arm states, sends service commands, and checks
/// the wire states, events and replies that come out.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
using geometry::Mat3;
using geometry::Vec3;
using geometry::Vec6;
using wire_msgs::msg::WireState;
namespace wf = estimation::wire_flags;

constexpr int kDomain = domain::kSensing;
const Vec6 kSensorWrench = (Vec6() << 0.10, -0.20, 0.05, 1.0, 2.0, -0.5).finished();  // (τ, f) sensor frame

/// Sensor axes in the wire frame and sensor origin in the wire frame used by the tests.
Mat3 sensor_rotation() {
  return (Eigen::AngleAxisd(0.5, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
          Eigen::AngleAxisd(0.3, Vec3::UnitX()))
      .toRotationMatrix();
}
const Vec3 kSensorOffset(-0.11, 0.02, 0.01);

std::string quat_yaml(const Mat3& R) {
  const Eigen::Quaterniond q(R);
  std::ostringstream s;
  s << std::setprecision(17) << "[" << q.w() << ", " << q.x() << ", " << q.y() << ", " << q.z() << "]";
  return s.str();
}

/// Closed form of the sensor → wire frame transform: f_w = R f, τ_w = R τ + p × R f.
Vec6 expected_wire_wrench(const Vec6& w) {
  const Mat3 R = sensor_rotation();
  const Vec3 f = R * w.tail<3>();
  Vec6 a;
  a.head<3>() = R * w.head<3>() + kSensorOffset.cross(f);
  a.tail<3>() = f;
  return a;
}

class SensingService : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string error;
    participant_ = make_participant(kDomain, "sensing-test", &error);
    ASSERT_TRUE(participant_) << error;
    raw_ = std::make_unique<dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType>>(
        participant_, dds::topics::kRawWrench, dds::Role::kSensorStream);
    arm_ = std::make_unique<dds::Publisher<wire_msgs::msg::ArmStatePubSubType>>(
        participant_, dds::topics::kArmState, dds::Role::kSensorStream);
    states_ = std::make_unique<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>>(
        participant_, dds::topics::kWireState, dds::Role::kSensorStream,
        dds::Subscriber<wire_msgs::msg::WireStatePubSubType>::Callback{}, dds::QosOptions{}, 100000);
    events_ = std::make_unique<dds::Subscriber<wire_msgs::msg::EventPubSubType>>(
        participant_, dds::topics::kEvents, dds::Role::kReliable);
  }
  void TearDown() override {
    if (service_) {
      const int rc = service_->terminate();
      EXPECT_EQ(rc, 0) << "SIGTERM must give exit 0\n" << service_->stderr_text();
    }
  }

  /// Starts the service with `section` (YAML under `ftwire-sensing:`) and waits for its
  /// endpoints to match ours.
  void start_service(const std::string& section) {
    const std::string path = write_config(
        "sensing", "dds:\n  domain_id: " + std::to_string(kDomain) + "\nftwire-sensing:\n" + section);
    service_ =
        std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-sensing"), "--config", path});
    ASSERT_TRUE(raw_->wait_for_readers(1, 20s)) << "service's raw wrench reader not matched\n"
                                                << service_->stderr_text();
    ASSERT_TRUE(states_->wait_for_writers(1, 20s)) << "service's wire state writer not matched";
  }

  /// Publishes `w` (sensor frame) with a fresh stamp; returns the stamp.
  std::int64_t publish_raw(const Vec6& w) {
    geometry_msgs::msg::WrenchStamped m;
    const std::int64_t stamp = ++last_stamp_ > dds::now_ns() ? last_stamp_ : (last_stamp_ = dds::now_ns());
    m.header().stamp(dds::to_msg_time(stamp));
    m.header().frame_id("ft_sensor");
    m.wrench(dds::to_wrench(w));
    EXPECT_TRUE(raw_->publish(m));
    return stamp;
  }

  /// Publishes `w` until a wire state with its raw stamp comes back (best effort: re-sends);
  /// also feeds every received state into received_.
  std::optional<WireState> roundtrip(const Vec6& w, std::chrono::milliseconds timeout = 5s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      const std::int64_t stamp = publish_raw(w);
      const auto until = std::chrono::steady_clock::now() + 200ms;
      while (std::chrono::steady_clock::now() < until) {
        states_->wait_for_count(states_->received() + 1, 20ms);
        collect();
        if (auto it = by_stamp_.find(stamp); it != by_stamp_.end()) return it->second;
      }
    }
    return std::nullopt;
  }

  void collect() {
    for (auto& s : states_->take_all()) {
      if (!(s.flags() & wf::kStale)) by_stamp_[dds::from_msg_time(s.raw_stamp())] = s;
      all_.push_back(std::move(s));
    }
  }

  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType>> raw_;
  std::unique_ptr<dds::Publisher<wire_msgs::msg::ArmStatePubSubType>> arm_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::WireStatePubSubType>> states_;
  std::unique_ptr<dds::Subscriber<wire_msgs::msg::EventPubSubType>> events_;
  std::unique_ptr<ChildProcess> service_;
  std::map<std::int64_t, WireState> by_stamp_;
  std::vector<WireState> all_;
  std::int64_t last_stamp_ = 0;
};

const std::string kFrameSection =
    "  pipeline:\n    frame: {rotation_quat_wxyz: " + quat_yaml(sensor_rotation()) +
    ", offset_m: [-0.11, 0.02, 0.01]}\n"
    "    filter: {type: none}\n"
    "    faults: {spike_enabled: false, stale_timeout_s: 0.5}\n"
    "    tare: {samples: 10}\n"
    "  fault_event_interval_s: 0.0\n";

TEST_F(SensingService, WireFrameWrenchFlagsStampsAndNaN) {
  start_service(kFrameSection);
  const auto s = roundtrip(kSensorWrench);
  ASSERT_TRUE(s.has_value()) << service_->stderr_text();
  const Vec6 a = dds::from_array(s->a());
  const Vec6 expected = expected_wire_wrench(kSensorWrench);
  EXPECT_LT((a - expected).norm(), 1e-12) << "got " << a.transpose() << "\nexpected " << expected.transpose();
  EXPECT_EQ(s->flags(), wf::kUncalibrated) << wf::to_string(s->flags());
  EXPECT_EQ(s->header().frame_id(), "base_wire");
  EXPECT_EQ(s->source(), "sim");
  EXPECT_EQ(dds::from_msg_time(s->header().stamp()), dds::from_msg_time(s->raw_stamp()));

  // A stream: one state per raw sample, strictly increasing seq, every raw stamp echoed.
  std::vector<std::int64_t> sent;
  for (int i = 0; i < 50; ++i) {
    sent.push_back(publish_raw(kSensorWrench * (1.0 + 0.01 * i)));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(wait_until(
      [&] {
        collect();
        return by_stamp_.count(sent.back()) > 0;
      },
      5s));
  int found = 0;
  for (std::size_t i = 0; i < sent.size(); ++i) {
    auto it = by_stamp_.find(sent[i]);
    if (it == by_stamp_.end()) continue;
    ++found;
    EXPECT_LT(
        (dds::from_array(it->second.a()) - expected_wire_wrench(kSensorWrench * (1.0 + 0.01 * i))).norm(),
        1e-12);
  }
  EXPECT_GE(found, 49) << "best-effort over loopback should lose (almost) nothing";
  for (std::size_t i = 1; i < all_.size(); ++i) EXPECT_GT(all_[i].seq(), all_[i - 1].seq());

  // NaN in → published with FLAG_NAN (never dropped) and a SENSOR_FAULT event. (Stale
  // heartbeats before the first sample also raised events: drop those first.)
  events_->take_all();
  Vec6 bad = kSensorWrench;
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  const auto n = roundtrip(bad);
  ASSERT_TRUE(n.has_value()) << "a NaN sample must be published, not dropped";
  EXPECT_TRUE(n->flags() & wf::kNan) << wf::to_string(n->flags());
  EXPECT_FALSE(wf::is_valid(n->flags()));
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& e : events_->take_all()) {
          if (e.kind() == wire_msgs::msg::Event_Constants::SENSOR_FAULT && e.source() == "ftwire-sensing" &&
              e.text().find("nonfinite") != std::string::npos && e.text().find("stale") == std::string::npos)
            return true;
        }
        return false;
      },
      5s))
      << "no SENSOR_FAULT event for the NaN sample";
  // The next good sample is good again.
  const auto g = roundtrip(kSensorWrench);
  ASSERT_TRUE(g.has_value());
  EXPECT_TRUE(wf::is_valid(g->flags())) << wf::to_string(g->flags());
}

TEST_F(SensingService, TareIsAppliedAndReplied) {
  start_service(kFrameSection);
  dds::Requester<wire_msgs::msg::ServiceCommandPubSubType, wire_msgs::msg::ServiceReplyPubSubType> requester(
      participant_, dds::topics::kServiceCommand, dds::topics::kServiceReply, "sensing-test");
  ASSERT_TRUE(requester.wait_for_peer(20s));
  // Feed the constant wrench continuously while the tare collects.
  std::atomic<bool> feeding{true};
  std::thread feeder([&] {
    while (feeding.load()) {
      publish_raw(kSensorWrench);
      std::this_thread::sleep_for(5ms);
    }
  });
  wire_msgs::msg::ServiceCommand cmd;
  cmd.target("ftwire-sensing");
  cmd.verb("tare");
  const auto reply = requester.call(cmd, 10s);
  ASSERT_TRUE(reply.has_value()) << "no reply to tare\n" << service_->stderr_text();
  EXPECT_TRUE(reply->ok()) << reply->message();
  EXPECT_EQ(reply->service(), "ftwire-sensing");
  EXPECT_EQ(reply->client(), requester.client());
  EXPECT_NE(reply->message().find("tare done"), std::string::npos) << reply->message();

  // Addressed to another service: no reply. Unknown verb: refused.
  cmd.target("ftwire-shape");
  EXPECT_FALSE(requester.call(cmd, 1s).has_value());
  cmd.target("*");
  cmd.verb("dance");
  const auto refused = requester.call(cmd, 10s);
  ASSERT_TRUE(refused.has_value());
  EXPECT_FALSE(refused->ok());
  EXPECT_NE(refused->message().find("dance"), std::string::npos);
  feeding.store(false);
  feeder.join();

  // After the tare the constant wrench reads zero.
  const auto s = roundtrip(kSensorWrench);
  ASSERT_TRUE(s.has_value());
  EXPECT_LT(dds::from_array(s->a()).norm(), 1e-9) << dds::from_array(s->a()).transpose();
  EXPECT_FALSE(s->flags() & wf::kTaring);
  // A different wrench reads the difference, transformed.
  const Vec6 delta = (Vec6() << 0.0, 0.0, 0.0, 0.5, 0.0, 0.0).finished();
  const auto d = roundtrip(kSensorWrench + delta);
  ASSERT_TRUE(d.has_value());
  EXPECT_LT((dds::from_array(d->a()) - expected_wire_wrench(delta)).norm(), 1e-9);
}

TEST_F(SensingService, GravityCompensationUsesArmStateOrientation) {
  const double mass = 0.5;
  const Vec3 cog(0.0, 0.0, 0.04);
  start_service(
      "  pipeline:\n    gravity: {mass_kg: 0.5, cog_m: [0, 0, 0.04]}\n    filter: {type: none}\n"
      "    faults: {spike_enabled: false, stale_timeout_s: 0.5}\n");
  const Vec6 wire = (Vec6() << 0.01, 0.02, -0.03, 0.3, -0.1, 0.2).finished();
  // No orientation yet: flagged, weight not removed.
  const auto before = roundtrip(wire);
  ASSERT_TRUE(before.has_value());
  EXPECT_TRUE(before->flags() & wf::kNoOrientation) << wf::to_string(before->flags());

  const Mat3 R = (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  wire_msgs::msg::ArmState arm;
  arm.base_world(dds::to_msg(geometry::make_pose(R, Vec3(0.1, 0.2, 0.3))));
  arm.second_world(dds::to_msg(geometry::Pose::Identity()));
  arm.b(dds::to_msg(geometry::Pose::Identity()));
  ASSERT_TRUE(arm_->wait_for_readers(1, 20s));
  // Identity sensor frame: R_world_sensor = R; the sensor reads wire + weight.
  const Vec3 fg = mass * R.transpose() * Vec3(0, 0, -9.80665);
  Vec6 load;
  load << cog.cross(fg), fg;
  std::optional<WireState> after;
  ASSERT_TRUE(wait_until(
      [&] {
        arm_->publish(arm);
        std::this_thread::sleep_for(10ms);
        after = roundtrip(wire + load, 1s);
        return after && !(after->flags() & wf::kNoOrientation);
      },
      10s))
      << "the arm state's orientation never reached the pipeline";
  EXPECT_LT((dds::from_array(after->a()) - wire).norm(), 1e-6)
      << dds::from_array(after->a()).transpose() << " vs " << wire.transpose();
  EXPECT_TRUE(wf::is_valid(after->flags())) << wf::to_string(after->flags());
}

TEST_F(SensingService, SilenceGivesStaleHeartbeats) {
  start_service("  pipeline:\n    faults: {stale_timeout_s: 0.05}\n  fault_event_interval_s: 0.0\n");
  ASSERT_TRUE(roundtrip(Vec6::Constant(0.1)).has_value());
  all_.clear();
  std::this_thread::sleep_for(500ms);
  collect();
  int stale = 0;
  for (const auto& s : all_) stale += (s.flags() & wf::kStale) ? 1 : 0;
  EXPECT_GE(stale, 3) << "no stale heartbeat while the sensor was silent";
}

TEST(SensingServiceConfig, BadConfigIsOneLineNamingTheKeyAndExit2) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"ftwire-sensing:\n  pipeline:\n    filter: {type: butterworth2, cutoff_hz: 80, rate_hz: 100}\n",
            "ftwire-sensing.pipeline.filter.cutoff_hz"},
           {"ftwire-sensing:\n  driver: usb\n", "ftwire-sensing.driver"},
           {"ftwire-sensing:\n  driver: netft\n", "ftwire-sensing.netft.address"},
           {"ftwire-sensing:\n  netft: {port: 70000}\n", "ftwire-sensing.netft.port"},
           {"ftwire-sensing:\n  tare_timout_s: 3\n", "ftwire-sensing.tare_timout_s"}}) {
    const std::string path = write_config("sensing-bad", text);
    const auto [rc, err] = run_to_exit({binary("ftwire-sensing"), "--config", path});
    EXPECT_EQ(rc, 2) << text << err;
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << err;
    EXPECT_NE(err.find(path), std::string::npos) << err;
  }
}

TEST(SensingServiceSignals, SigtermExitsZero) {
  const std::string path =
      write_config("sensing-sig", "dds:\n  domain_id: " + std::to_string(kDomain) + "\n");
  ChildProcess p({binary("ftwire-sensing"), "--config", path});
  ASSERT_TRUE(wait_until([&] { return p.stderr_text().find("on DDS domain") != std::string::npos; }, 20s))
      << p.stderr_text();
  p.signal(SIGTERM);
  const auto rc = p.wait(10s);
  ASSERT_TRUE(rc.has_value()) << "did not stop on SIGTERM";
  EXPECT_EQ(*rc, 0) << p.stderr_text();
  EXPECT_NE(p.stderr_text().find("SIGTERM"), std::string::npos);
}

}  // namespace
}  // namespace ftwire::test
