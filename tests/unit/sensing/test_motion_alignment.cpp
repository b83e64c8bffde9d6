// Motion alignment: arm states interpolated to the wrench samples' stamps, J⁻¹ δb per sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/low_pass_filter.hpp"
#include "ftwire/sensing/motion_alignment.hpp"

namespace ftwire::sensing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

ProcessedSample sample(std::int64_t t, const Vec6& w = Vec6::Zero()) {
  ProcessedSample s;
  s.stamp_ns = t;
  s.wrench = w;
  return s;
}

// A well-conditioned J (rad and m per N·m and N), fixed seed.
Mat6 some_jacobian() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Mat6 J = Mat6::Identity() * 0.8;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) J(i, j) += u(rng);
  return J;
}

// Straight-line (one-parameter subgroup) motion b(t) = b0 · exp(t · V) over [0, T].
struct Line {
  Pose b0 = geometry::exp_se3((Vec6() << 0.1, -0.2, 0.3, 0.5, 0.2, -0.1).finished());
  Vec6 V = (Vec6() << 0.4, -0.3, 0.2, 0.05, -0.1, 0.08).finished();  // rad/s, m/s (body)
  Pose at(double t) const { return b0 * geometry::exp_se3(V * t); }
};

ArmMotionState arm(std::int64_t t, const Pose& b, bool moving, const std::optional<Mat6>& J) {
  ArmMotionState s;
  s.stamp_ns = t;
  s.b = b;
  s.moving = moving;
  s.jacobian = J;
  return s;
}

TEST(MotionAligner, SplitsAConstantVelocityMotionInProportionToTime) {
  // Arm states every 20 ms at t = 0, 20, …; samples every 10 ms at t = 3, 13, 23, … An arm state
  // arrives 7 ms after its stamp (after the samples of its tick) or 30 ms before the samples it
  // covers (the wrench takes the longer path): the predictions must be the same.
  const Line line;
  const Mat6 J = some_jacobian();
  const Vec6 rate = J.inverse() * line.V;  // N·m/s, N/s: the wrench rate the motion explains
  for (std::int64_t arrival_ms : {7, -30}) {
    struct Arrival {
      std::int64_t at;
      bool arm;
      std::int64_t stamp;
    };
    std::vector<Arrival> arrivals;
    for (std::int64_t ta = 0; ta <= 400 * kMs; ta += 20 * kMs)
      arrivals.push_back({ta + arrival_ms * kMs, true, ta});
    for (std::int64_t ts = 3 * kMs; ts < 400 * kMs; ts += 10 * kMs) arrivals.push_back({ts, false, ts});
    std::stable_sort(arrivals.begin(), arrivals.end(),
                     [](const Arrival& x, const Arrival& y) { return x.at < y.at; });
    MotionAligner al;
    std::vector<AlignedSample> all;
    for (const auto& ev : arrivals) {
      const std::size_t before = all.size();
      if (ev.arm) {
        ASSERT_TRUE(
            al.add_arm_state(arm(ev.stamp, line.at(1e-9 * static_cast<double>(ev.stamp)), true, J), all));
      } else {
        al.add_sample(sample(ev.stamp), all);
      }
      for (std::size_t i = before; i < all.size(); ++i)
        EXPECT_LE(all[i].sample.stamp_ns, *all[i].hint.state_stamp_ns)
            << "released before an arm state covered it";
    }
    EXPECT_EQ(al.queued(), 0U);
    ASSERT_EQ(all.size(), 40U) << arrival_ms;  // samples at 3 … 393 ms, each once, in order
    for (std::size_t i = 0; i < all.size(); ++i) {
      EXPECT_EQ(all[i].sample.stamp_ns, 3 * kMs + static_cast<std::int64_t>(i) * 10 * kMs);
      EXPECT_TRUE(all[i].hint.arm_moving);
      ASSERT_TRUE(all[i].hint.predicted_delta) << i;
      // The first sample's share starts at the first arm state (t = 0), 3 ms before it.
      const double dt = i == 0 ? 0.003 : 0.010;
      EXPECT_LT((*all[i].hint.predicted_delta - rate * dt).norm(), 1e-9 * rate.norm())
          << i << " " << arrival_ms;
    }
  }
}

TEST(MotionAligner, TheSumOverAMotionIsJInverseTimesTheLogOfTheWholeMotion) {
  // Uneven arm-state spacing and a sample exactly on an arm-state stamp.
  const Line line;
  const Mat6 J = some_jacobian();
  MotionAligner al;
  std::vector<AlignedSample> out;
  const std::vector<std::int64_t> arm_t = {0, 17, 40, 41, 66, 90, 118};  // ms
  al.add_arm_state(arm(0, line.at(0.0), true, J), out);
  std::size_t a = 1;
  for (std::int64_t ts = 5; ts <= 115; ts += 5) {
    al.add_sample(sample(ts * kMs), out);
    while (a < arm_t.size() && arm_t[a] <= ts + 3) {
      al.add_arm_state(arm(arm_t[a] * kMs, line.at(1e-3 * static_cast<double>(arm_t[a])), true, J), out);
      ++a;
    }
  }
  while (a < arm_t.size()) {
    al.add_arm_state(arm(arm_t[a] * kMs, line.at(1e-3 * static_cast<double>(arm_t[a])), true, J), out);
    ++a;
  }
  ASSERT_EQ(out.size(), 23U);
  Vec6 sum = Vec6::Zero();
  for (const auto& r : out) {
    ASSERT_TRUE(r.hint.predicted_delta);
    sum += *r.hint.predicted_delta;
  }
  const Vec6 expected = J.inverse() * geometry::log_se3(line.at(0.0).inverse() * line.at(0.115));
  EXPECT_LT((sum - expected).norm(), 1e-9 * expected.norm());
}

TEST(MotionAligner, ASampleWaitsAtMostMaxWaitAndIsThenReleasedWithoutPrediction) {
  MotionAlignmentConfig c;
  c.max_wait_s = 0.05;
  MotionAligner al(c);
  std::vector<AlignedSample> out;
  al.add_arm_state(arm(0, Pose::Identity(), true, some_jacobian()), out);
  for (int k = 1; k <= 10; ++k) al.add_sample(sample(k * 10 * kMs), out);  // no arm state: peer dead
  // 10 ms … 100 ms queued; those older than 100 − 50 ms are due.
  ASSERT_EQ(out.size(), 4U);
  for (const auto& r : out) {
    EXPECT_FALSE(r.hint.predicted_delta);
    EXPECT_TRUE(r.hint.arm_moving) << "the last known flag";
    EXPECT_EQ(r.hint.state_stamp_ns, 0);
  }
  EXPECT_EQ(al.queued(), 6U);
  out.clear();
  al.flush(out);
  EXPECT_EQ(out.size(), 6U);
  EXPECT_EQ(al.queued(), 0U);
}

TEST(MotionAligner, NoPredictionWithoutAUsableJacobianOrAcrossALongGap) {
  const Line line;
  const Mat6 J = some_jacobian();
  Mat6 singular = J;
  singular.row(5) = singular.row(4);
  Mat6 bad = J;
  bad(2, 3) = std::nan("");
  struct Case {
    const char* name;
    std::optional<Mat6> J;
    std::int64_t gap_ms;
  };
  for (const Case& cs : {Case{"no J", std::nullopt, 20}, Case{"singular J", singular, 20},
                         Case{"NaN in J", bad, 20}, Case{"gap > max_interval_s", J, 300}}) {
    MotionAligner al;
    std::vector<AlignedSample> out;
    al.add_arm_state(arm(0, line.at(0.0), true, J), out);
    const std::int64_t t1 = cs.gap_ms * kMs;
    al.add_sample(sample(t1 / 2), out);
    al.add_sample(sample(t1 - kMs), out);
    al.add_arm_state(arm(t1, line.at(1e-9 * static_cast<double>(t1)), true, cs.J), out);
    ASSERT_FALSE(out.empty()) << cs.name;
    for (const auto& r : out) {
      EXPECT_FALSE(r.hint.predicted_delta) << cs.name;
      EXPECT_TRUE(r.hint.arm_moving) << cs.name;
    }
    // The chain restarts: the next interval's first sample gets only its own share.
    out.clear();
    al.add_sample(sample(t1 + 10 * kMs), out);
    al.add_arm_state(arm(t1 + 20 * kMs, line.at(1e-9 * static_cast<double>(t1 + 20 * kMs)), true, J), out);
    ASSERT_EQ(out.size(), 1U) << cs.name;
    ASSERT_TRUE(out[0].hint.predicted_delta) << cs.name;
    const Vec6 expected = J.inverse() * line.V * 0.010;
    EXPECT_LT((*out[0].hint.predicted_delta - expected).norm(), 1e-9 * expected.norm()) << cs.name;
  }
}

TEST(MotionAligner, StaleOrNonFiniteArmStatesAndLateSamples) {
  MotionAligner al;
  std::vector<AlignedSample> out;
  EXPECT_TRUE(al.add_arm_state(arm(20 * kMs, Pose::Identity(), false, some_jacobian()), out));
  EXPECT_FALSE(al.add_arm_state(arm(20 * kMs, Pose::Identity(), false, some_jacobian()), out));
  EXPECT_FALSE(al.add_arm_state(arm(10 * kMs, Pose::Identity(), false, some_jacobian()), out));
  Pose nan_pose = Pose::Identity();
  nan_pose.translation().x() = std::nan("");
  EXPECT_FALSE(al.add_arm_state(arm(30 * kMs, nan_pose, false, some_jacobian()), out));
  al.add_sample(sample(15 * kMs), out);  // older than the first arm state: at once, no prediction
  ASSERT_EQ(out.size(), 1U);
  EXPECT_FALSE(out[0].hint.predicted_delta);
  EXPECT_EQ(out[0].hint.state_stamp_ns, 20 * kMs);
  for (double v : {0.0, -1.0, std::nan("")}) {
    MotionAlignmentConfig c;
    c.max_wait_s = v;
    EXPECT_THROW(MotionAligner{c}, std::invalid_argument);
  }
  MotionAlignmentConfig c;
  c.max_condition = 0.5;
  EXPECT_TRUE(c.validate());
}

TEST(MotionAligner, LateSamplesUseTheHistoryAndNeverCountMotionTwice) {
  const Line line;
  const Mat6 J = some_jacobian();
  const Vec6 rate = J.inverse() * line.V;
  MotionAlignmentConfig c;
  c.history_s = 0.1;
  MotionAligner al(c);
  std::vector<AlignedSample> out;
  for (std::int64_t t = 0; t <= 300 * kMs; t += 20 * kMs)
    al.add_arm_state(arm(t, line.at(1e-9 * static_cast<double>(t)), true, J), out);
  // Kept: the state at 200 ms (start of the oldest interval) and later.
  al.add_sample(sample(150 * kMs), out);  // older than the history: no prediction
  al.add_sample(sample(250 * kMs), out);  // within it: only its own interval's share (from 240 ms)
  al.add_sample(sample(270 * kMs), out);  // the same chain as the previous one: 20 ms
  al.add_sample(sample(260 * kMs), out);  // out of order: no prediction, nothing subtracted twice
  al.add_sample(sample(290 * kMs), out);  // 20 ms since the newest released sample (270 ms)
  ASSERT_EQ(out.size(), 5U);
  EXPECT_FALSE(out[0].hint.predicted_delta);
  const double expected_s[] = {0.0, 0.010, 0.020, 0.0, 0.020};
  for (int i : {1, 2, 4}) {
    ASSERT_TRUE(out[i].hint.predicted_delta) << i;
    EXPECT_LT((*out[i].hint.predicted_delta - rate * expected_s[i]).norm(), 1e-9 * rate.norm()) << i;
  }
  EXPECT_FALSE(out[3].hint.predicted_delta);
}

TEST(MotionAligner, FiltersThePredictionLikeTheMeasurement) {
  // A steady motion measured through a 20 Hz Butterworth at 100 Hz lags by ≈ 11 ms; the
  // prediction filtered alike leaves nothing over, the raw one leaves rate × lag.
  const Line line;
  const Mat6 J = some_jacobian();
  const Vec6 rate = J.inverse() * line.V;
  LowPassConfig lp;
  lp.type = FilterType::kButterworth2;
  lp.cutoff_hz = 20.0;
  lp.rate_hz = 100.0;
  for (bool filter_prediction : {true, false}) {
    MotionAlignmentConfig c;
    if (filter_prediction) c.filter = lp;
    MotionAligner al(c);
    LowPassFilter measured(lp);
    std::vector<AlignedSample> out;
    Vec6 predicted = Vec6::Zero();
    Vec6 last_measured = Vec6::Zero();
    al.add_arm_state(arm(0, line.at(0.0), true, J), out);
    for (int k = 1; k <= 100; ++k) {  // 1 s at 100 Hz, arm states every 20 ms
      const std::int64_t t = k * 10 * kMs;
      last_measured = measured.apply(
          J.inverse() * geometry::log_se3(line.at(0.0).inverse() * line.at(1e-9 * static_cast<double>(t))));
      al.add_sample(sample(t), out);
      if (k % 2 == 0) al.add_arm_state(arm(t, line.at(1e-9 * static_cast<double>(t)), true, J), out);
    }
    ASSERT_EQ(out.size(), 100U);
    for (const auto& r : out) predicted += *r.hint.predicted_delta;
    const double left_over = (last_measured - predicted).norm();  // N·m, N
    if (filter_prediction) {
      EXPECT_LT(left_over, 1e-9 * rate.norm());
    } else {
      EXPECT_GT(left_over, 0.005 * rate.norm()) << "the raw prediction leads the filtered measurement";
      EXPECT_LT(left_over, 0.02 * rate.norm());
    }
  }
}

// The detector fed through the aligner: a fast motion that crosses the still threshold is
// explained, and a contact smaller than threshold_moving during that motion is found; without a
// J the same contact is judged with threshold_moving and missed.
TEST(MotionAligner, LetsTheDetectorFindAContactDuringMotionAtTheStillThreshold) {
  const Line line;
  const Vec6 a0 = (Vec6() << 0.01, -0.02, 0.005, 0.3, 0.1, -0.05).finished();
  CollisionConfig cc = CollisionConfig::for_wire(0.055, 0.82);  // normalised units
  cc.threshold = 1.0;
  cc.threshold_moving = 4.0;
  auto normalised_norm = [&](const Vec6& w) {
    return (Vec6() << w.head<3>() / cc.torque_scale_nm, w.tail<3>() / cc.force_scale_n).finished().norm();
  };
  // Stiffness chosen so that the motion changes the wrench by 1.8 units per 50 ms window.
  const Mat6 J = some_jacobian() * (normalised_norm(some_jacobian().inverse() * line.V * 0.05) / 1.8);
  const double motion_per_window = normalised_norm(J.inverse() * line.V * 0.05);
  ASSERT_GT(motion_per_window, 1.5 * cc.threshold) << "the motion alone must cross the still threshold";
  const Vec6 hit = (Vec6() << 0, 0, 0, 0, 0.16, 0).finished();  // 0.16 N ≈ 1.95 units
  ASSERT_GT(normalised_norm(hit), 1.5 * cc.threshold);
  ASSERT_LT(normalised_norm(hit) + motion_per_window, cc.threshold_moving);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  for (bool with_j : {true, false}) {
    for (bool contact : {false, true}) {
      CollisionDetector det(cc);
      MotionAligner al;
      std::vector<AlignedSample> out;
      int events = 0;
      std::int64_t first_event = -1;
      const std::int64_t hit_t = 403 * kMs;
      for (std::int64_t t = 3 * kMs; t < 1000 * kMs; t += 10 * kMs) {
        // The true wrench follows the motion exactly (a = a0 + J⁻¹ ξ(t)), plus the contact.
        Vec6 w = a0 + J.inverse() *
                          geometry::log_se3(line.at(0.0).inverse() * line.at(1e-9 * static_cast<double>(t)));
        if (contact && t >= hit_t) w += hit;
        for (int i = 0; i < 6; ++i) w(i) += noise(rng);
        al.add_sample(sample(t, w), out);
        if ((t - 3 * kMs) % (20 * kMs) == 10 * kMs) {  // an arm state every 20 ms, after its tick
          const std::int64_t ta = t + 7 * kMs;
          al.add_arm_state(arm(ta, line.at(1e-9 * static_cast<double>(ta)), true,
                               with_j ? std::optional<Mat6>(J) : std::nullopt),
                           out);
        }
        for (const auto& r : out) {
          if (auto e = det.update(r.sample, r.hint)) {
            ++events;
            if (first_event < 0) first_event = e->stamp_ns;
          }
        }
        out.clear();
      }
      if (!contact) {
        EXPECT_EQ(events, 0) << (with_j ? "explained motion raised an event"
                                        : "unexplained motion, θ_moving");
      } else if (with_j) {
        EXPECT_EQ(events, 1);
        EXPECT_EQ(first_event, hit_t) << "the first sample after the contact";
      } else {
        EXPECT_EQ(events, 0) << "without J the contact is below threshold_moving";
      }
    }
  }
}

}  // namespace
}  // namespace ftwire::sensing
