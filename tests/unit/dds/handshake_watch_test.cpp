/// dds::HandshakeWatch on hand-made Health reports: when the set counts as authenticated, when a
/// pending handshake becomes a stall (kHandshakeStallS), whom it restarts, and what it ignores.
#include "ftwire/dds/handshake_watch.hpp"

#include <gtest/gtest.h>

#include "ftwire/dds/health.hpp"

namespace ftwire::dds {
namespace {
using Clock = HandshakeWatch::Clock;
const std::vector<std::string> kServices = {"ftwire-sim", "ftwire-sensing", "ftwire-arm"};

wire_msgs::msg::Health report(const std::string& service, std::uint32_t peers,
                              std::vector<std::string> pending = {}, HealthState state = HealthState::kOk) {
  wire_msgs::msg::Health h;
  h.service(service);
  h.peers(peers);
  h.peers_unauthenticated(std::move(pending));
  h.state(static_cast<std::uint8_t>(state));
  return h;
}
Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

TEST(HandshakeWatch, CompleteOnlyWhenEveryServiceCountsAllPeersAndNonePending) {
  HandshakeWatch w(kServices, "operator");
  const auto t = Clock::now();
  EXPECT_FALSE(w.complete(t)) << "no reports yet";
  w.add(report("ftwire-sim", 3));
  w.add(report("ftwire-sensing", 3));
  EXPECT_FALSE(w.complete(t)) << "ftwire-arm has not reported";
  w.add(report("ftwire-arm", 2));
  EXPECT_FALSE(w.complete(t)) << "ftwire-arm counts 2 peers: two services and the operator make 3";
  w.add(report("ftwire-arm", 3, {}, HealthState::kStarting));
  EXPECT_FALSE(w.complete(t)) << "a starting service is not ready";
  w.add(report("ftwire-arm", 4, {}, HealthState::kDegraded));
  EXPECT_TRUE(w.complete(t)) << "degraded counts as running; more peers (a CLI) are fine";
  EXPECT_FALSE(w.stalled());
}

TEST(HandshakeWatch, PendingBecomesStallAfterTheThresholdAndRestartsTheLaterStarted) {
  HandshakeWatch w(kServices, "operator");
  const auto t = Clock::now();
  w.add(report("ftwire-sim", 3));
  w.add(report("ftwire-sensing", 3, {"ftwire-arm"}));
  w.add(report("ftwire-arm", 3));
  EXPECT_FALSE(w.complete(t));
  EXPECT_FALSE(w.stalled()) << "just seen pending";
  EXPECT_FALSE(w.complete(t + seconds(kHandshakeStallS - 0.1)));
  EXPECT_FALSE(w.stalled()) << "pending for less than kHandshakeStallS";
  EXPECT_FALSE(w.complete(t + seconds(kHandshakeStallS + 0.1)));
  ASSERT_TRUE(w.stalled());
  EXPECT_EQ(w.stalled()->reporter, "ftwire-sensing");
  EXPECT_EQ(w.stalled()->peer, "ftwire-arm");
  EXPECT_EQ(w.stalled()->restart, "ftwire-arm") << "ftwire-arm was started after ftwire-sensing";

  // Reported the other way round, the later started is the reporter itself.
  HandshakeWatch v(kServices, "operator");
  v.add(report("ftwire-sim", 3));
  v.add(report("ftwire-sensing", 3));
  v.add(report("ftwire-arm", 3, {"ftwire-sim"}));
  v.complete(t);
  v.complete(t + seconds(kHandshakeStallS));
  ASSERT_TRUE(v.stalled());
  EXPECT_EQ(v.stalled()->restart, "ftwire-arm");
}

TEST(HandshakeWatch, StallWithTheObserverRestartsTheService) {
  HandshakeWatch w(kServices, "operator");
  const auto t = Clock::now();
  w.add(report("ftwire-sim", 3, {"operator"}));
  w.add(report("ftwire-sensing", 3));
  w.add(report("ftwire-arm", 3));
  w.complete(t);
  w.complete(t + seconds(kHandshakeStallS + 1.0));
  ASSERT_TRUE(w.stalled());
  EXPECT_EQ(w.stalled()->restart, "ftwire-sim") << "the observer is never the one restarted";
}

TEST(HandshakeWatch, StrangersAreIgnoredAndAResolvedHandshakeForgetsItsTime) {
  HandshakeWatch w(kServices, "operator");
  const auto t = Clock::now();
  w.add(report("ftwire-sim", 4, {"intruder"}));
  w.add(report("ftwire-sensing", 3));
  w.add(report("ftwire-arm", 3, {"ftwire-sensing"}));
  EXPECT_FALSE(w.complete(t)) << "ftwire-arm still waits for ftwire-sensing";
  w.add(report("ftwire-arm", 3));
  EXPECT_TRUE(w.complete(t + seconds(1.0))) << "a pending stranger does not hold the system back";
  // The same pair pending again later starts a new clock.
  w.add(report("ftwire-arm", 3, {"ftwire-sensing"}));
  EXPECT_FALSE(w.complete(t + seconds(kHandshakeStallS + 2.0)));
  EXPECT_FALSE(w.stalled()) << "pending again since just now, not since t";
  EXPECT_FALSE(w.complete(t + seconds(2.0 * kHandshakeStallS + 2.5)));
  EXPECT_TRUE(w.stalled());
  w.reset();
  EXPECT_FALSE(w.complete(t + seconds(3.0 * kHandshakeStallS))) << "reset forgets every report";
  EXPECT_FALSE(w.stalled());
}

}  // namespace
}  // namespace ftwire::dds
