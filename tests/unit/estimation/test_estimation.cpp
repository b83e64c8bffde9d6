/// common/estimation without DDS: the analytic backend reproduces rod::forward, parameters are
/// swapped and refused correctly, the flag encoding, and the latest-value mailbox.
#include <gtest/gtest.h>

#include <limits>
#include <thread>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/estimation/latest_mailbox.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::estimation {
namespace {

const Vec6 kA = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();

double polyline_length(const std::vector<Vec3>& pts) {
  double s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) s += (pts[i] - pts[i - 1]).norm();
  return s;
}

TEST(AnalyticBackend, EqualsForwardModel) {
  rod::WireParams p;
  ShapeOptions o;
  AnalyticBackend b(p, o);
  EXPECT_EQ(b.model(), "kirchhoff");
  const ShapeEstimate e = b.estimate(kA);
  ASSERT_TRUE(e.ok) << e.error;
  const rod::ForwardResult r = rod::forward(p, kA, AnalyticBackend::to_forward_options(o));
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(e.points.size(), 100u);
  ASSERT_EQ(e.points.size(), r.points.size());
  for (std::size_t i = 0; i < e.points.size(); ++i) EXPECT_EQ((e.points[i] - r.points[i]).norm(), 0.0) << i;
  EXPECT_TRUE(e.tip.isApprox(r.tip));
  EXPECT_EQ(e.stable, r.stable);
  EXPECT_EQ(e.singular, r.singular);
  EXPECT_TRUE(e.frames.empty());
  // Inextensible rod: the centreline is as long as the wire (chords slightly shorter).
  EXPECT_NEAR(polyline_length(e.points), p.L, 1e-3 * p.L);
  EXPECT_NEAR(e.points.front().norm(), 0.0, 1e-15);
}

TEST(AnalyticBackend, OptionsArePassedOn) {
  ShapeOptions o;
  o.points = 7;
  o.frames = true;
  o.stability = false;
  AnalyticBackend b(rod::WireParams{}, o);
  const auto e = b.estimate(kA);
  ASSERT_TRUE(e.ok);
  EXPECT_EQ(e.points.size(), 7u);
  EXPECT_EQ(e.frames.size(), 7u);
  EXPECT_FALSE(e.stable) << "stability not tested must not report stable";
}

TEST(AnalyticBackend, SetParamsChangesLengthAndRefusesInvalid) {
  AnalyticBackend b(rod::WireParams{}, ShapeOptions{});
  rod::WireParams p;
  p.c = Vec3(0.214, 0.278, 0.278);
  p.L = 0.63;
  ASSERT_FALSE(b.set_params(p).has_value());
  auto e = b.estimate(kA);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(polyline_length(e.points), 0.63, 1e-3);

  rod::WireParams bad = p;
  bad.L = -1.0;
  EXPECT_TRUE(b.set_params(bad).has_value());
  EXPECT_DOUBLE_EQ(b.params().L, 0.63) << "an invalid update must keep the previous parameters";
}

TEST(AnalyticBackend, NonFiniteStateIsAnErrorNotAThrow) {
  AnalyticBackend b(rod::WireParams{}, ShapeOptions{});
  Vec6 a = kA;
  a(2) = std::numeric_limits<double>::quiet_NaN();
  const auto e = b.estimate(a);
  EXPECT_FALSE(e.ok);
  EXPECT_FALSE(e.error.empty());
}

TEST(MakeBackend, UnknownNameAndBadOptions) {
  std::string error;
  EXPECT_EQ(make_backend("sncae", rod::WireParams{}, ShapeOptions{}, error), nullptr);
  EXPECT_NE(error.find("sncae"), std::string::npos);
  ShapeOptions o;
  o.points = 1;
  error.clear();
  EXPECT_EQ(make_backend("analytic", rod::WireParams{}, o, error), nullptr);
  EXPECT_NE(error.find("points"), std::string::npos) << error;
  EXPECT_NE(make_backend("analytic", rod::WireParams{}, ShapeOptions{}, error), nullptr);
}

TEST(WireFlags, ValidityAndNames) {
  using namespace wire_flags;
  EXPECT_TRUE(is_valid(0));
  EXPECT_TRUE(is_valid(kLost | kUncalibrated | kMalformed | kTaring));
  for (auto f : {kNan, kSaturated, kSpike, kStale, kDeviceStatus, kNoOrientation})
    EXPECT_FALSE(is_valid(f)) << f;
  EXPECT_EQ(to_string(0), "ok");
  EXPECT_EQ(to_string(kNan | kLost), "nan|lost");
  EXPECT_EQ(to_string(1u << 30), "bit30");
}

TEST(LatestMailbox, OverwritesAndCountsSkipped) {
  LatestMailbox<int> box;
  EXPECT_FALSE(box.take(std::chrono::milliseconds(1)).has_value());
  box.put(1);
  box.put(2);
  box.put(3);
  EXPECT_EQ(box.skipped(), 2u);
  EXPECT_EQ(box.take(std::chrono::milliseconds(1)), 3);
  EXPECT_FALSE(box.take(std::chrono::milliseconds(1)).has_value());
}

TEST(LatestMailbox, BoundedBacklogKeepsTheNewestInOrder) {
  LatestMailbox<int> box(3);
  for (int i = 1; i <= 5; ++i) box.put(i);
  EXPECT_EQ(box.skipped(), 2u);
  EXPECT_EQ(box.take(std::chrono::milliseconds(0)), 3);
  EXPECT_EQ(box.take(std::chrono::milliseconds(0)), 4);
  EXPECT_EQ(box.take(std::chrono::milliseconds(0)), 5);
  EXPECT_FALSE(box.take(std::chrono::milliseconds(0)).has_value());
}

TEST(LatestMailbox, WakesWorkerAndClose) {
  LatestMailbox<int> box;
  std::thread producer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    box.put(42);
  });
  EXPECT_EQ(box.take(std::chrono::seconds(5)), 42);
  producer.join();
  std::thread closer([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    box.close();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(box.take(std::chrono::seconds(5)).has_value());
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "close() must wake take()";
  closer.join();
}

}  // namespace
}  // namespace ftwire::estimation
