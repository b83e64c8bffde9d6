/// Unit tests of common/dds: QoS presets, time and geometry conversions, participant
/// configuration checks, latched vs command durability, polling and callback readers,
/// request/reply keyed by request id, and the health publisher.
#include <gtest/gtest.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <cmath>
#include <thread>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/health.hpp"
#include "ftwire/dds/qos.hpp"
#include "ftwire/dds/request_log.hpp"
#include "ftwire/dds/request_reply.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/test/domains.hpp"

namespace ftwire::dds {
namespace {
namespace fd = eprosima::fastdds::dds;
using namespace std::chrono_literals;

std::shared_ptr<Participant> make(int domain, const std::string& name) {
  ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = name;
  std::string error;
  auto p = Participant::create(pc, &error);
  EXPECT_TRUE(p) << error;
  return p;
}

TEST(Qos, PresetsSetEveryPolicyExplicitly) {
  const auto sensor = writer_qos(Role::kSensorStream);
  EXPECT_EQ(sensor.reliability().kind, fd::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor.durability().kind, fd::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(sensor.history().kind, fd::KEEP_LAST_HISTORY_QOS);
  EXPECT_LE(sensor.history().depth, 16);

  const auto cmd = reader_qos(Role::kCommand, QosOptions{0.25, 3.0, 8});
  EXPECT_EQ(cmd.reliability().kind, fd::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(cmd.durability().kind, fd::VOLATILE_DURABILITY_QOS) << "a command must never be replayed";
  EXPECT_EQ(cmd.history().depth, 1);
  EXPECT_DOUBLE_EQ(cmd.deadline().period.to_ns() * 1e-9, 0.25);

  const auto latched = writer_qos(Role::kLatched);
  EXPECT_EQ(latched.reliability().kind, fd::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(latched.durability().kind, fd::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(latched.history().depth, 1);

  const auto health = reader_qos(Role::kHealth);
  EXPECT_EQ(health.reliability().kind, fd::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(health.liveliness().kind, fd::AUTOMATIC_LIVELINESS_QOS);
  EXPECT_DOUBLE_EQ(health.liveliness().lease_duration.to_ns() * 1e-9, 3.0);
  // Unkeyed, written by every service: the reader's one history must hold a report of each of
  // the seven services of a deployment between two takes; the writer keeps only its newest.
  EXPECT_GE(health.history().depth, 7 * 4);
  EXPECT_EQ(writer_qos(Role::kHealth).history().depth, 1);
}

TEST(Topics, UseTheRos2Prefix) {
  for (auto t : {topics::kRawWrench, topics::kWireState, topics::kShape, topics::kParams, topics::kHealth,
                 topics::kGripperCommand, topics::kPlanRequest, topics::kEvents, topics::kTruth}) {
    EXPECT_EQ(t.substr(0, 3), "rt/") << t;
  }
}

TEST(Time, RoundTripsIncludingNegativeAndNanosecondCarry) {
  for (std::int64_t ns : {std::int64_t{0}, std::int64_t{1}, std::int64_t{999999999}, std::int64_t{1000000000},
                          std::int64_t{-1}, std::int64_t{-1500000000}, std::int64_t{1765700000123456789}}) {
    const auto t = to_msg_time(ns);
    EXPECT_LT(t.nanosec(), 1000000000u) << ns;
    EXPECT_EQ(from_msg_time(t), ns);
  }
  EXPECT_EQ(to_msg_time(-1).sec(), -1);
  EXPECT_EQ(to_msg_time(-1).nanosec(), 999999999u);
  const auto a = now_ns();
  const auto b = now_ns();
  EXPECT_LE(a, b);
  EXPECT_GT(a, std::int64_t{1600000000} * 1000000000);  // after 2020
}

TEST(Convert, PoseRoundTripAndQuaternionNormalisation) {
  geometry::Vec6 xi;
  xi << 0.3, -1.1, 2.0, 0.1, -0.2, 0.35;
  const geometry::Pose T = geometry::exp_se3(xi);
  const geometry::Pose back = from_msg(to_msg(T));
  EXPECT_LT((back.matrix() - T.matrix()).norm(), 1e-12);

  geometry_msgs::msg::Pose p = to_msg(T);
  p.orientation().x(p.orientation().x() * 3.0);  // not unit any more
  p.orientation().y(p.orientation().y() * 3.0);
  p.orientation().z(p.orientation().z() * 3.0);
  p.orientation().w(p.orientation().w() * 3.0);
  EXPECT_LT((from_msg(p).linear() - T.linear()).norm(), 1e-12);
  geometry_msgs::msg::Pose zero;  // all-zero quaternion → identity, not NaN
  zero.orientation().w(0.0);
  EXPECT_TRUE(from_msg(zero).linear().isApprox(geometry::Mat3::Identity()));
}

TEST(Convert, WrenchIsTorqueFirst) {
  geometry::Vec6 a;
  a << 1, 2, 3, 4, 5, 6;
  const auto w = to_wrench(a);
  EXPECT_EQ(w.torque().x(), 1);
  EXPECT_EQ(w.force().x(), 4);
  EXPECT_EQ(from_wrench(w), a);
  EXPECT_EQ(from_array(to_array(a)), a);
}

TEST(ParticipantConfig, RejectsBadFieldsWithOneLine) {
  ParticipantConfig pc;
  pc.domain_id = 233;
  ASSERT_TRUE(pc.validate());
  EXPECT_NE(pc.validate()->find("domain_id"), std::string::npos);
  pc.domain_id = 5;
  pc.profiles_file = "/nonexistent/profiles.xml";
  EXPECT_NE(pc.validate()->find("profiles"), std::string::npos);
  pc.profiles_file.clear();
  pc.discovery_server = "127.0.0.1";
  EXPECT_NE(pc.validate()->find("host:port"), std::string::npos);
  pc.discovery_server = "127.0.0.1:11811";
  EXPECT_FALSE(pc.validate());
  pc.security.enabled = true;
  EXPECT_NE(pc.validate()->find("security.identity_ca"), std::string::npos);
  std::string error;
  EXPECT_EQ(Participant::create(pc, &error), nullptr);
  EXPECT_NE(error.find("security"), std::string::npos);
}

TEST(PubSub, LatchedReachesALateJoinerButACommandIsNeverReplayed) {
  auto writer_side = make(test::domain::kDdsUnitLatched, "latched-writer");
  Publisher<wire_msgs::msg::WireParamsPubSubType> params(writer_side, topics::kParams, Role::kLatched);
  Publisher<wire_msgs::msg::GripperCommandPubSubType> cmd(writer_side, topics::kGripperCommand,
                                                          Role::kCommand);
  wire_msgs::msg::WireParams p1;
  p1.length(0.5);
  wire_msgs::msg::WireParams p2;
  p2.length(0.82);
  ASSERT_TRUE(params.publish(p1));
  ASSERT_TRUE(params.publish(p2));  // depth 1: only the newest is kept
  wire_msgs::msg::GripperCommand c;
  c.request_id(7);
  ASSERT_TRUE(cmd.publish(c));

  auto late = make(test::domain::kDdsUnitLatched, "late-joiner");
  Subscriber<wire_msgs::msg::WireParamsPubSubType> params_in(late, topics::kParams, Role::kLatched);
  Subscriber<wire_msgs::msg::GripperCommandPubSubType> cmd_in(late, topics::kGripperCommand, Role::kCommand);
  ASSERT_TRUE(params_in.wait_for_count(1, 10s));
  ASSERT_TRUE(cmd_in.wait_for_writers(1, 10s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(params_in.received(), 1u);
  EXPECT_DOUBLE_EQ(params_in.latest()->length(), 0.82);
  EXPECT_EQ(cmd_in.received(), 0u) << "a command published before the reader joined was replayed";
}

TEST(PubSub, CallbackAndPollingModesAndBoundedQueue) {
  auto p = make(test::domain::kDdsUnit, "pubsub");
  std::atomic<int> calls{0};
  Subscriber<wire_msgs::msg::WireStatePubSubType> cb(
      p, "rt/test/ws", Role::kReliable, [&](const wire_msgs::msg::WireState& m, const SampleMeta& meta) {
        EXPECT_GT(meta.source_stamp_ns, 0);
        EXPECT_GE(meta.receive_stamp_ns, meta.source_stamp_ns - 1000000);
        calls += static_cast<int>(m.seq() > 0);
      });
  Subscriber<wire_msgs::msg::WireStatePubSubType> poll(p, "rt/test/ws", Role::kReliable, {}, {}, 4);
  Publisher<wire_msgs::msg::WireStatePubSubType> out(p, "rt/test/ws", Role::kReliable);
  ASSERT_TRUE(out.wait_for_readers(2, 10s));
  for (int i = 1; i <= 10; ++i) {
    wire_msgs::msg::WireState m;
    m.seq(static_cast<unsigned long long>(i));
    ASSERT_TRUE(out.publish(m));
  }
  ASSERT_TRUE(poll.wait_for_count(10, 10s));
  ASSERT_TRUE(cb.wait_for_count(10, 10s));
  EXPECT_EQ(calls.load(), 10);
  EXPECT_TRUE(cb.take_all().empty()) << "callback mode must not queue";
  const auto q = poll.take_all();
  ASSERT_EQ(q.size(), 4u) << "queue capacity not honoured";
  EXPECT_EQ(q.back().seq(), 10u);
  EXPECT_EQ(q.front().seq(), 7u);
  EXPECT_EQ(poll.dropped(), 6u);
  EXPECT_EQ(poll.latest()->seq(), 10u);
}

TEST(PubSub, TopicNameWithAnotherTypeIsRefused) {
  auto p = make(test::domain::kDdsUnit, "clash");
  Publisher<wire_msgs::msg::WireStatePubSubType> a(p, "rt/test/clash", Role::kReliable);
  EXPECT_THROW((Publisher<wire_msgs::msg::WireParamsPubSubType>(p, "rt/test/clash", Role::kReliable)),
               std::runtime_error);
}

TEST(RequestReply, RepliesAreMatchedByRequestIdAndTimeoutsAreReported) {
  using Cmd = wire_msgs::msg::ServiceCommandPubSubType;
  using Rep = wire_msgs::msg::ServiceReplyPubSubType;
  auto server_p = make(test::domain::kDdsUnitRequest, "server");
  auto client_p = make(test::domain::kDdsUnitRequest, "client");
  Publisher<Rep> replies(server_p, topics::kServiceReply, Role::kReliable);
  std::atomic<int> served{0};
  Subscriber<Cmd> requests(server_p, topics::kServiceCommand, Role::kReliable,
                           [&](const wire_msgs::msg::ServiceCommand& c, const SampleMeta&) {
                             if (c.verb() == "ignore") return;
                             // a stale reply for another id first: must not be taken as the answer
                             wire_msgs::msg::ServiceReply wrong;
                             wrong.request_id(c.request_id() + 1000);
                             wrong.client(c.client());
                             wrong.message("wrong");
                             replies.publish(wrong);
                             wire_msgs::msg::ServiceReply r;
                             r.request_id(c.request_id());
                             r.client(c.client());
                             r.ok(true);
                             r.message("echo:" + c.argument());
                             replies.publish(r);
                             ++served;
                           });
  Requester<Cmd, Rep> req(client_p, topics::kServiceCommand, topics::kServiceReply, "test");
  ASSERT_TRUE(req.wait_for_peer(10s));
  ASSERT_TRUE(replies.wait_for_readers(1, 10s));
  for (int i = 0; i < 3; ++i) {
    wire_msgs::msg::ServiceCommand c;
    c.verb("ping");
    c.argument(std::to_string(i));
    const auto r = req.call(c, 5s);
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(r->ok());
    EXPECT_EQ(r->message(), "echo:" + std::to_string(i));
  }
  wire_msgs::msg::ServiceCommand silent;
  silent.verb("ignore");
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(req.call(silent, 300ms).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 3s) << "timeout not honoured";
  EXPECT_EQ(served.load(), 3);
}

TEST(RequestReply, AResentRequestRunsOnceAndALostReplyIsAnsweredAgain) {
  using Cmd = wire_msgs::msg::ServiceCommandPubSubType;
  using Rep = wire_msgs::msg::ServiceReplyPubSubType;
  auto server_p = make(test::domain::kDdsUnitResend, "server");
  auto client_p = make(test::domain::kDdsUnitResend, "client");
  Publisher<Rep> replies(server_p, topics::kServiceReply, Role::kReliable);
  RequestLog<wire_msgs::msg::ServiceReply> log;
  std::atomic<int> runs{0};
  std::atomic<int> arrivals{0};
  Subscriber<Cmd> requests(server_p, topics::kServiceCommand, Role::kReliable,
                           [&](const wire_msgs::msg::ServiceCommand& c, const SampleMeta&) {
                             ++arrivals;
                             if (!log.admit(c, replies)) return;
                             const int run = ++runs;
                             wire_msgs::msg::ServiceReply r;
                             r.request_id(c.request_id());
                             r.client(c.client());
                             r.ok(true);
                             r.message("run " + std::to_string(run));
                             log.record(r);
                             // The first reply is lost, as when the client's reader is not matched yet.
                             if (run > 1) replies.publish(r);
                           });
  Requester<Cmd, Rep> req(client_p, topics::kServiceCommand, topics::kServiceReply, "test");
  ASSERT_TRUE(req.wait_for_peer(10s));
  ASSERT_TRUE(replies.wait_for_readers(1, 10s));
  wire_msgs::msg::ServiceCommand c;
  c.verb("step");
  EXPECT_FALSE(req.call(c, 400ms).has_value()) << "without a resend the lost reply must time out";
  EXPECT_EQ(arrivals.load(), 1);

  req.set_resend_interval(100ms);
  runs = 0;
  arrivals = 0;  // the next call has a new request id: the log has not seen it
  const auto r = req.call(c, 5s);
  ASSERT_TRUE(r.has_value()) << "the resend must be answered from the log";
  EXPECT_EQ(r->message(), "run 1") << "the answer is the first run's reply";
  EXPECT_EQ(runs.load(), 1) << "a resent request must not run again";
  EXPECT_GE(arrivals.load(), 2);

  // A second call is a new request (new id): it runs.
  const auto r2 = req.call(c, 5s);
  ASSERT_TRUE(r2.has_value());
  EXPECT_EQ(runs.load(), 2);
}

TEST(RequestLog, ForgetsTheOldestBeyondItsCapacityAndDropsARepeatStillRunning) {
  struct Req {
    std::string c;
    std::uint64_t id;
    const std::string& client() const { return c; }
    std::uint64_t request_id() const { return id; }
  };
  struct Writer {
    std::vector<wire_msgs::msg::ServiceReply> sent;
    void publish(const wire_msgs::msg::ServiceReply& r) { sent.push_back(r); }
  } w;
  RequestLog<wire_msgs::msg::ServiceReply> log(2);
  EXPECT_TRUE(log.admit(Req{"a", 1}, w));
  EXPECT_FALSE(log.admit(Req{"a", 1}, w)) << "still running: dropped";
  EXPECT_TRUE(w.sent.empty()) << "no reply yet to send again";
  EXPECT_TRUE(log.admit(Req{"b", 1}, w)) << "same id, other client: a new request";
  wire_msgs::msg::ServiceReply r;
  r.client("a");
  r.request_id(1);
  r.message("done");
  log.record(r);
  EXPECT_FALSE(log.admit(Req{"a", 1}, w));
  ASSERT_EQ(w.sent.size(), 1U);
  EXPECT_EQ(w.sent[0].message(), "done");
  EXPECT_TRUE(log.admit(Req{"a", 2}, w));  // evicts ("a", 1)
  EXPECT_TRUE(log.admit(Req{"a", 1}, w)) << "forgotten beyond the capacity";
}

/// An error degrades an ok service for the hold time after the last error, then it is ok again
/// with the error still named; set_state overrides, and a service set degraded stays so.
TEST(Health, AnErrorDegradesForTheHoldTimeThenOkAgain) {
  auto p = make(test::domain::kDdsUnit, "health-hold");
  HealthPublisher h(p, "unit-test-hold", 1.0, 0.3);
  h.set_state(HealthState::kOk);
  h.set_error("transient");
  EXPECT_EQ(h.state(), HealthState::kDegraded);
  std::this_thread::sleep_for(100ms);
  h.publish_now();
  EXPECT_EQ(h.state(), HealthState::kDegraded) << "within the hold";
  h.set_error("again");  // restarts the hold
  std::this_thread::sleep_for(200ms);
  h.publish_now();
  EXPECT_EQ(h.state(), HealthState::kDegraded) << "0.2 s after the last error, hold 0.3 s";
  std::this_thread::sleep_for(200ms);
  h.publish_now();
  EXPECT_EQ(h.state(), HealthState::kOk) << "0.4 s after the last error";
  h.set_state(HealthState::kDegraded);  // degraded for good, by the service
  std::this_thread::sleep_for(400ms);
  h.publish_now();
  EXPECT_EQ(h.state(), HealthState::kDegraded) << "a degraded state set by the service stays";
  h.set_state(HealthState::kError);
  h.set_error("while in error");
  std::this_thread::sleep_for(400ms);
  h.publish_now();
  EXPECT_EQ(h.state(), HealthState::kError) << "an error state is not touched";
}

TEST(Health, PublishesRatesMemoryAndStateAndAFinalStoppingReport) {
  auto p = make(test::domain::kDdsUnit, "health");
  Subscriber<wire_msgs::msg::HealthPubSubType> in(p, topics::kHealth, Role::kHealth);
  {
    HealthPublisher h(p, "unit-test-service", 10.0);
    ASSERT_TRUE(in.wait_for_writers(1, 10s));
    h.set_state(HealthState::kOk);
    for (int i = 0; i < 5; ++i) {
      h.count_in(100);
      h.count_out(10);
      std::this_thread::sleep_for(100ms);
    }
    h.set_error("boom");
    ASSERT_TRUE(in.wait_for_count(3, 10s));
    const auto latest = in.latest();
    ASSERT_TRUE(latest);
    EXPECT_EQ(latest->service(), "unit-test-service");
    EXPECT_GT(latest->rss_mib(), 1.0);
    EXPECT_LT(latest->rss_mib(), 4096.0);
    EXPECT_EQ(latest->pid(), static_cast<uint32_t>(getpid()));
    EXPECT_EQ(h.state(), HealthState::kDegraded) << "an error must degrade an ok service";
  }
  std::this_thread::sleep_for(200ms);
  const auto all = in.take_all();
  ASSERT_FALSE(all.empty());
  double max_rate = 0.0;
  for (const auto& m : all) max_rate = std::max(max_rate, m.rate_in());
  EXPECT_GT(max_rate, 300.0);  // 100 msgs per 100 ms ≈ 1000/s
  EXPECT_LT(max_rate, 3000.0);
  EXPECT_EQ(all.back().state(), static_cast<uint8_t>(HealthState::kStopping));
  EXPECT_EQ(all.back().last_error(), "boom");
}

}  // namespace
}  // namespace ftwire::dds

namespace ftwire::dds {
namespace {
TEST(Profiles, ShippedXmlProfilesLoadAndCarryTraffic) {
  for (const char* file : {"/deploy/dds/profiles.xml", "/deploy/dds/profiles-udp-only.xml"}) {
    ParticipantConfig pc;
    pc.domain_id = test::domain::kDdsUnit;
    pc.name = "profiles";
    pc.profiles_file = std::string(FTWIRE_SOURCE_DIR) + file;
    std::string error;
    auto p = Participant::create(pc, &error);
    ASSERT_TRUE(p) << file << ": " << error;
    Subscriber<wire_msgs::msg::WireStatePubSubType> in(p, std::string("rt/test/profiles") + file,
                                                       Role::kReliable);
    Publisher<wire_msgs::msg::WireStatePubSubType> out(p, std::string("rt/test/profiles") + file,
                                                       Role::kReliable);
    ASSERT_TRUE(out.wait_for_readers(1, 10s)) << file;
    wire_msgs::msg::WireState m;
    m.seq(42);
    ASSERT_TRUE(out.publish(m));
    ASSERT_TRUE(in.wait_for_count(1, 10s)) << file;
    EXPECT_EQ(in.latest()->seq(), 42u);
  }
  ParticipantConfig bad;
  bad.profiles_file = "/nonexistent.xml";
  std::string error;
  EXPECT_EQ(Participant::create(bad, &error), nullptr);
  EXPECT_NE(error.find("/nonexistent.xml"), std::string::npos);
}
}  // namespace
}  // namespace ftwire::dds
