/// control::PoseCommandMonitor: the state a pose-commanded arm reports to the controller —
/// moving until within tolerance for the settle time, refused when the command times out or the
/// measured pose goes stale, latched until the next command.
#include "ftwire/control/pose_command_monitor.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace ftwire::control {
namespace {

constexpr std::int64_t kMs = 1000000;

Pose at(double x, double angle_z = 0.0) {
  Pose p = Pose::Identity();
  p.translation() = Vec3(x, 0.2, 0.0);
  p.linear() = Eigen::AngleAxisd(angle_z, Vec3::UnitZ()).toRotationMatrix();
  return p;
}

PoseCommandRules rules() {
  PoseCommandRules r;
  r.position_tolerance_m = 0.001;
  r.orientation_tolerance_rad = 0.01;
  r.settle_time_s = 0.05;
  r.command_timeout_s = 1.0;
  r.pose_timeout_s = 0.2;
  return r;
}

TEST(PoseCommandMonitor, NothingBeforeTheFirstPoseThenIdle) {
  PoseCommandMonitor m(rules());
  EXPECT_FALSE(m.state(0).has_value());
  m.measured(at(0.3), 10 * kMs);
  const auto s = m.state(11 * kMs);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->moving);
  EXPECT_EQ(s->last_command_id, 0u);
  EXPECT_EQ(s->status, "ok");
  EXPECT_NEAR(s->b.translation().x(), 0.3, 1e-15);
}

TEST(PoseCommandMonitor, ReachedOnlyAfterTheSettleTimeWithinTolerance) {
  PoseCommandMonitor m(rules());
  m.measured(at(0.30), 0);
  m.commanded(at(0.32), 7, 1 * kMs);
  EXPECT_TRUE(m.state(2 * kMs)->moving);
  EXPECT_EQ(m.state(2 * kMs)->last_command_id, 7u);
  // On its way: 1.5 mm off is outside the 1 mm tolerance.
  m.measured(at(0.3185), 100 * kMs);
  EXPECT_TRUE(m.state(101 * kMs)->moving);
  // Within tolerance (0.5 mm, 5 mrad) from t = 200 ms: still moving 40 ms later …
  m.measured(at(0.3195, 0.005), 200 * kMs);
  m.measured(at(0.3196, 0.005), 240 * kMs);
  EXPECT_TRUE(m.state(241 * kMs)->moving);
  // … an excursion out of tolerance restarts the settle clock …
  m.measured(at(0.3170), 245 * kMs);
  m.measured(at(0.3199), 260 * kMs);
  m.measured(at(0.3199), 300 * kMs);
  EXPECT_TRUE(m.state(301 * kMs)->moving);
  // … reached 50 ms after re-entering.
  m.measured(at(0.3199), 310 * kMs);
  const auto s = m.state(311 * kMs);
  EXPECT_FALSE(s->moving);
  EXPECT_EQ(s->status, "ok");
  EXPECT_EQ(s->last_command_id, 7u);
  // Latched: noise after arrival does not make it move again.
  m.measured(at(0.325), 320 * kMs);
  EXPECT_FALSE(m.state(321 * kMs)->moving);
}

TEST(PoseCommandMonitor, OrientationCounts) {
  PoseCommandMonitor m(rules());
  m.measured(at(0.3), 0);
  m.commanded(at(0.3, 0.1), 1, 0);
  for (int t = 10; t <= 200; t += 10) m.measured(at(0.3, 0.085), t * kMs);  // 15 mrad off
  EXPECT_TRUE(m.state(201 * kMs)->moving);
}

TEST(PoseCommandMonitor, CommandTimeoutRefusesWithTheRemainingError) {
  PoseCommandMonitor m(rules());
  m.measured(at(0.3), 0);
  m.commanded(at(0.35), 3, 0);
  for (int t = 10; t <= 1000; t += 10) m.measured(at(0.34), t * kMs);  // stuck 10 mm short
  EXPECT_TRUE(m.state(1000 * kMs)->moving);
  const auto s = m.state(1001 * kMs);
  EXPECT_FALSE(s->moving);
  EXPECT_EQ(s->last_command_id, 3u);
  EXPECT_EQ(s->status.rfind("refused: target not reached within 1.00 s", 0), 0u) << s->status;
  EXPECT_NE(s->status.find("10.0 mm"), std::string::npos) << s->status;
  // A new command clears the refusal.
  m.commanded(at(0.34), 4, 1002 * kMs);
  EXPECT_TRUE(m.state(1003 * kMs)->moving);
  EXPECT_EQ(m.state(1003 * kMs)->status, "ok");
}

TEST(PoseCommandMonitor, StaleMeasuredPoseRefusesTheCommand) {
  PoseCommandMonitor m(rules());
  m.measured(at(0.3), 0);
  m.commanded(at(0.31), 5, 10 * kMs);
  EXPECT_TRUE(m.state(199 * kMs)->moving);
  const auto s = m.state(201 * kMs);  // 201 ms since the last pose > 200 ms
  EXPECT_FALSE(s->moving);
  EXPECT_EQ(s->status.rfind("refused: no measured pose for", 0), 0u) << s->status;
  // Idle and stale: reported, but it is not a refusal of anything.
  PoseCommandMonitor idle(rules());
  idle.measured(at(0.3), 0);
  EXPECT_EQ(idle.state(500 * kMs)->status.rfind("stale:", 0), 0u);
}

}  // namespace
}  // namespace ftwire::control
