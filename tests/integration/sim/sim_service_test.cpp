/// ftwire-sim as a real process over real DDS, in lockstep mode: a gripper command goes in, arm
/// state, raw wrench, markers and ground truth come out, consistent with each other.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <gtest/gtest.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <algorithm>
#include <fstream>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"
#include "ftwire/test/time_scale.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
// Waits for ftwire-sim to build its world and match the test's endpoints are scaled(): the
// ASan-built simulator's rod numerics run 4–90× slower.
namespace topics = dds::topics;

std::string write_config(const std::string& body) {
  const std::string path = temp_dir("sim") + "/sim.yaml";
  std::ofstream(path) << "dds: {domain_id: " << domain::kSim << "}\nftwire-sim:\n" << body;
  return path;
}

TEST(SimService, CommandInArmStateWrenchMarkersAndTruthOut) {
  const auto cfg = write_config(
      "  mode: lockstep\n  tick: 0.01\n  truth_rate_hz: 100\n"
      "  world: {seed: 5, arm: {position_noise_std: 0, rotation_noise_std_deg: 0}}\n");
  ChildProcess sim({binary("ftwire-sim"), "--config", cfg});

  dds::ParticipantConfig pc;
  pc.domain_id = domain::kSim;
  pc.name = "sim-test";
  std::string error;
  auto p = dds::Participant::create(pc, &error);
  ASSERT_TRUE(p) << error;
  dds::Subscriber<geometry_msgs::msg::WrenchStampedPubSubType> raw(p, topics::kRawWrench,
                                                                   dds::Role::kSensorStream);
  dds::Subscriber<wire_msgs::msg::MarkerSetPubSubType> markers(p, topics::kMarkers, dds::Role::kSensorStream);
  dds::Subscriber<wire_msgs::msg::ArmStatePubSubType> arm(p, topics::kArmState, dds::Role::kSensorStream);
  dds::Subscriber<wire_msgs::msg::WireTruthPubSubType> truth(p, topics::kTruth, dds::Role::kSensorStream);
  dds::Publisher<wire_msgs::msg::GripperCommandPubSubType> cmd(p, topics::kGripperCommand,
                                                               dds::Role::kCommand);
  dds::Requester<wire_msgs::msg::ServiceCommandPubSubType, wire_msgs::msg::ServiceReplyPubSubType> svc(
      p, topics::kServiceCommand, topics::kServiceReply, "sim-test");
  ASSERT_TRUE(svc.wait_for_peer(scaled(20s))) << sim.stderr_text();
  ASSERT_TRUE(cmd.wait_for_readers(1, scaled(20s)));
  ASSERT_TRUE(truth.wait_for_writers(1, scaled(20s)));
  ASSERT_TRUE(raw.wait_for_writers(1, scaled(20s)));

  int ticks = 0;
  auto step = [&](int n) {
    ticks += n;
    wire_msgs::msg::ServiceCommand c;
    c.target("ftwire-sim");
    c.verb("step");
    c.argument(std::to_string(n));
    const auto r = svc.call(c, 30s);
    ASSERT_TRUE(r.has_value()) << "no reply to step";
    ASSERT_TRUE(r->ok()) << r->message();
  };
  step(5);
  ASSERT_TRUE(truth.wait_for_count(1, 10s));
  const auto t0 = *truth.latest();
  const geometry::Pose b0 = dds::from_msg(t0.b());
  // Lockstep: nothing moves without a step.
  const auto n_raw = raw.received();
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(raw.received(), n_raw) << "lockstep sim advanced on its own";

  // Command a 2 cm move along the base y axis.
  geometry::Pose target = b0;
  target.translation() += geometry::Vec3(0.0, 0.02, 0.0);
  wire_msgs::msg::GripperCommand c;
  c.request_id(77);
  c.target(dds::to_msg(target));
  ASSERT_TRUE(cmd.publish(c));
  for (int i = 0; i < 40; ++i) {
    step(10);
    const auto a = arm.latest();
    if (a && a->last_command_id() == 77 && !a->moving()) break;
  }
  const auto a = arm.latest();
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->last_command_id(), 77u);
  EXPECT_FALSE(a->moving());
  EXPECT_EQ(a->status(), "ok");
  const geometry::Pose b1 = dds::from_msg(a->b());
  EXPECT_LT((b1.translation() - target.translation()).norm(), 1e-3) << "noise-free arm missed its target";
  // second_world = base_world · b
  const geometry::Pose sw = dds::from_msg(a->second_world());
  const geometry::Pose bw = dds::from_msg(a->base_world());
  EXPECT_LT(((bw * b1).matrix() - sw.matrix()).norm(), 1e-9);

  // Truth: the shape starts at the base and ends at b; raw wrench arrived at the sensor rate.
  const auto t1 = *truth.latest();
  ASSERT_GE(t1.points().size(), 2u);
  EXPECT_LT(dds::from_point(t1.points().front()).norm(), 1e-9);
  EXPECT_LT((dds::from_point(t1.points().back()) - dds::from_msg(t1.b()).translation()).norm(), 1e-6);
  // 100 Hz sensor, 10 ms ticks: one sample per tick (best-effort, so allow a few losses).
  EXPECT_GE(static_cast<double>(raw.received()), 0.9 * ticks) << ticks << " ticks";
  EXPECT_LE(static_cast<double>(raw.received()), 1.0 * ticks + 1) << ticks << " ticks";
  const auto w = raw.latest();
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(w->header().frame_id(), "ft_sensor");
  EXPECT_TRUE(dds::from_wrench(w->wrench()).allFinite());
  EXPECT_GT(dds::from_wrench(w->wrench()).norm(), 1e-3) << "sensor reads nothing (gripper weight at least)";

  // Markers: unordered, in the base frame, each within a few mm of the true centreline.
  ASSERT_TRUE(markers.wait_for_count(1, 5s));
  const auto m = *markers.latest();
  EXPECT_FALSE(m.ordered());
  EXPECT_GE(m.markers().size(), 6u);
  EXPECT_LE(m.markers().size(), 11u);
  for (const auto& mk : m.markers()) {
    double best = 1e9;
    const auto x = dds::from_point(mk);
    for (std::size_t k = 0; k + 1 < t1.points().size(); ++k) {
      const auto p0 = dds::from_point(t1.points()[k]);
      const auto p1 = dds::from_point(t1.points()[k + 1]);
      const double s = std::clamp((x - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p0 + s * (p1 - p0) - x).norm());
    }
    EXPECT_LT(best, 0.005) << "marker far from the wire";
  }
  EXPECT_EQ(sim.terminate(), 0) << sim.stderr_text();
}

TEST(SimService, UnreachableCommandIsRefusedWithAReason) {
  const auto cfg = write_config("  mode: lockstep\n  truth_rate_hz: 100\n  world: {seed: 2}\n");
  ChildProcess sim({binary("ftwire-sim"), "--config", cfg});
  dds::ParticipantConfig pc;
  pc.domain_id = domain::kSim;
  pc.name = "sim-test-2";
  std::string error;
  auto p = dds::Participant::create(pc, &error);
  ASSERT_TRUE(p) << error;
  dds::Subscriber<wire_msgs::msg::ArmStatePubSubType> arm(p, topics::kArmState, dds::Role::kSensorStream);
  dds::Publisher<wire_msgs::msg::GripperCommandPubSubType> cmd(p, topics::kGripperCommand,
                                                               dds::Role::kCommand);
  dds::Requester<wire_msgs::msg::ServiceCommandPubSubType, wire_msgs::msg::ServiceReplyPubSubType> svc(
      p, topics::kServiceCommand, topics::kServiceReply, "sim-test-2");
  ASSERT_TRUE(svc.wait_for_peer(scaled(20s)));
  ASSERT_TRUE(cmd.wait_for_readers(1, scaled(20s)));
  wire_msgs::msg::GripperCommand c;
  c.request_id(9);
  geometry::Pose far = geometry::Pose::Identity();
  far.translation() = geometry::Vec3(5.0, 0.0, 0.0);  // beyond the wire's length
  c.target(dds::to_msg(far));
  ASSERT_TRUE(cmd.publish(c));
  wire_msgs::msg::ServiceCommand s;
  s.target("ftwire-sim");
  s.verb("step");
  s.argument("3");
  for (int i = 0; i < 20 && !(arm.latest() && arm.latest()->last_command_id() == 9); ++i) {
    ASSERT_TRUE(svc.call(s, 20s).has_value());
  }
  ASSERT_TRUE(arm.latest().has_value());
  EXPECT_EQ(arm.latest()->last_command_id(), 9u);
  EXPECT_EQ(arm.latest()->status().rfind("refused: ", 0), 0u) << arm.latest()->status();
  EXPECT_EQ(sim.terminate(), 0);
}

TEST(SimService, BadWorldConfigIsOneLineExit2) {
  for (const std::string body :
       {"  mode: sometimes\n", "  world: {sensor: {rate_hz: -5}}\n", "  world: {wire: {preset: copper}}\n"}) {
    const auto cfg = write_config(body);
    ChildProcess sim({binary("ftwire-sim"), "--config", cfg});
    EXPECT_EQ(sim.wait(20s), 2) << body << sim.stderr_text();
    const auto err = sim.stderr_text();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find(cfg), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace ftwire::test
