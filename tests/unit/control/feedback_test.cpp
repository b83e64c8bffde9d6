/// Feedback rule of one step (settle, then average n valid samples) and staleness.
#include <gtest/gtest.h>

#include "ftwire/control/feedback_gate.hpp"

namespace ftwire::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(WrenchAverager, AveragesTheFirstNFiniteSamples) {
  WrenchAverager avg(3);
  EXPECT_FALSE(avg.mean());
  EXPECT_TRUE(avg.add(Vec6::Constant(1.0)));
  EXPECT_FALSE(avg.add(Vec6::Constant(NAN)));
  EXPECT_TRUE(avg.add(Vec6::Constant(2.0)));
  EXPECT_FALSE(avg.ready());
  EXPECT_TRUE(avg.add(Vec6::Constant(6.0)));
  ASSERT_TRUE(avg.mean());
  EXPECT_EQ(*avg.mean(), Vec6::Constant(3.0));
  avg.add(Vec6::Constant(100.0));  // after n: ignored
  EXPECT_EQ(*avg.mean(), Vec6::Constant(3.0));
  avg.reset();
  EXPECT_FALSE(avg.mean());
}

TEST(FeedbackGate, OnlySamplesAfterTheArmSettledOnTheCommandCount) {
  FeedbackGate g(2, 0.5);
  g.begin(0);
  g.wire_state(Vec6::Constant(9.0), true, 1 * kMs);  // before any arm report: not feedback
  g.arm_state(false, 77, 2 * kMs);                   // settled on whatever it did before
  EXPECT_TRUE(g.settled());
  g.wire_state(Vec6::Constant(1.0), true, 3 * kMs);
  g.wire_state(Vec6::Constant(3.0), true, 4 * kMs);
  ASSERT_TRUE(g.feedback());
  EXPECT_EQ(*g.feedback(), Vec6::Constant(2.0));

  g.command_sent(5, 5 * kMs);
  EXPECT_FALSE(g.settled());
  EXPECT_FALSE(g.feedback());
  g.wire_state(Vec6::Constant(9.0), true, 6 * kMs);  // arm still on its way
  g.arm_state(false, 4, 7 * kMs);                    // an older command: not ours
  g.arm_state(true, 5, 8 * kMs);                     // ours, still moving
  g.wire_state(Vec6::Constant(9.0), true, 9 * kMs);
  EXPECT_FALSE(g.settled());
  g.arm_state(false, 5, 10 * kMs);
  EXPECT_TRUE(g.settled());
  g.wire_state(Vec6::Constant(4.0), false, 11 * kMs);  // flagged: not feedback
  g.wire_state(Vec6::Constant(4.0), true, 12 * kMs);
  EXPECT_FALSE(g.feedback());
  g.wire_state(Vec6::Constant(6.0), true, 13 * kMs);
  ASSERT_TRUE(g.feedback());
  EXPECT_EQ(*g.feedback(), Vec6::Constant(5.0));
  EXPECT_EQ(g.waiting_ns(20 * kMs), 0);
}

TEST(FeedbackGate, StaleWhenNoValidSampleWithinTheTimeout) {
  FeedbackGate g(1, 0.5);
  g.begin(1000 * kMs);
  EXPECT_FALSE(g.stale(1400 * kMs));
  EXPECT_TRUE(g.stale(1501 * kMs));  // nothing since begin()
  g.wire_state(Vec6::Zero(), true, 1450 * kMs);
  EXPECT_FALSE(g.stale(1900 * kMs));
  g.wire_state(Vec6::Zero(), false, 1920 * kMs);  // flagged samples do not refresh
  g.wire_state(Vec6::Constant(NAN), true, 1930 * kMs);
  EXPECT_TRUE(g.stale(1951 * kMs));
  EXPECT_NEAR(g.monitor().age_s(1950 * kMs), 0.5, 1e-12);
}

}  // namespace
}  // namespace ftwire::control
