// Collision detector and model monitor.
#include <gtest/gtest.h>

#include <random>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/model_monitor.hpp"

namespace ftwire::sensing {
namespace {

constexpr std::int64_t kMs = 1'000'000;

ProcessedSample ps(std::int64_t t, const Vec6& w, std::uint32_t flags = 0) {
  ProcessedSample s;
  s.stamp_ns = t;
  s.wrench = w;
  s.flags = flags;
  return s;
}

// Nitinol 2 mm, L = 0.82 m: torque unit c2/L ≈ 0.067 N·m, force unit c2/L² ≈ 0.082 N.
CollisionConfig nitinol() { return CollisionConfig::for_wire(0.055, 0.82); }

struct Stream {
  std::mt19937 rng{17};
  std::normal_distribution<double> noise{0.0, 0.002};  // N·m / N, filtered sensor noise
  Vec6 base = (Vec6() << 0.01, -0.02, 0.005, 0.3, 0.1, -0.05).finished();
  Vec6 at(const Vec6& extra) {
    Vec6 w = base + extra;
    for (int i = 0; i < 6; ++i) w(i) += noise(rng);
    return w;
  }
};

TEST(CollisionDetector, StepDetectedOnceWithJump) {
  CollisionDetector d(nitinol());
  Stream st;
  const Vec6 step = (Vec6() << 0.0, 0.0, 0.0, 0.0, 0.25, 0.0).finished();  // 0.25 N ≈ 3 units
  int events = 0;
  std::optional<CollisionEvent> first;
  for (int k = 0; k < 1000; ++k) {  // 100 Hz, 10 s, step at t = 5 s
    const std::int64_t t = k * 10 * kMs;
    auto e = d.update(ps(t, st.at(k >= 500 ? step : Vec6::Zero())));
    if (e) {
      ++events;
      if (!first) first = e;
    }
  }
  ASSERT_EQ(events, 1);
  EXPECT_EQ(first->stamp_ns, 500 * 10 * kMs);  // first sample after the step: no delay
  EXPECT_LE(first->stamp_ns - first->reference_stamp_ns, 50 * kMs);
  EXPECT_NEAR(first->wrench_jump(4), 0.25, 0.02);
  EXPECT_NEAR(first->measured_jump(4), 0.25, 0.02);
  EXPECT_GT(first->magnitude, first->threshold);
}

TEST(CollisionDetector, AveragedEndsDelayAStepByTheClosedFormCount) {
  // Noise-free step of s normalised units with k samples averaged at each end: once j of the
  // newest k are after the step the measured jump is s·j/k, so the event comes at the first j
  // with s·j/k > θ, i.e. j = floor(θ·k/s) + 1 (here θ = 1.5, k = 5, s = 2 → j = 4).
  CollisionConfig c = nitinol();
  c.average_samples = 5;
  c.threshold = 1.5;
  c.window_s = 0.1;
  CollisionDetector d(c);
  const double s_units = 2.0;
  const Vec6 step = (Vec6() << 0.0, 0.0, 0.0, 0.0, s_units * c.force_scale_n, 0.0).finished();
  std::optional<CollisionEvent> first;
  int first_k = -1;
  for (int k = 0; k < 200 && !first; ++k) {
    first = d.update(ps(k * 10 * kMs, k >= 100 ? step : Vec6::Zero()));
    if (first) first_k = k;
  }
  ASSERT_TRUE(first);
  EXPECT_EQ(first_k, 100 + 4 - 1);
  EXPECT_NEAR(first->magnitude, s_units * 4.0 / 5.0, 1e-9);
}

TEST(CollisionDetector, AveragingReducesNoiseByRootK) {
  // White noise σ per axis: the jump of two k-sample means has σ·sqrt(2/k) per axis.
  auto spread = [](int k) {
    CollisionConfig c = nitinol();
    c.average_samples = k;
    c.window_s = 0.2;
    c.threshold = 1e9;
    c.threshold_moving = 1e9;
    CollisionDetector d(c);
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, 1.0);
    double sum2 = 0.0;
    int count = 0;
    for (int i = 0; i < 20000; ++i) {
      Vec6 w;
      for (int a = 0; a < 3; ++a) w(a) = n(rng) * c.torque_scale_nm;
      for (int a = 3; a < 6; ++a) w(a) = n(rng) * c.force_scale_n;
      d.update(ps(i * 10 * kMs, w));
      if (i > 50) {
        sum2 += d.last_magnitude() * d.last_magnitude();
        ++count;
      }
    }
    return std::sqrt(sum2 / count);  // E|e|² = 6 · 2σ²/k with σ = 1
  };
  EXPECT_NEAR(spread(1), std::sqrt(12.0), 0.1);
  EXPECT_NEAR(spread(4), std::sqrt(3.0), 0.05);
}

TEST(CollisionDetector, LateMotionFlagHoldsStillThresholdCrossings) {
  // A jump between the still and the moving threshold, seen before the arm state that covers
  // it: held; emitted (with the crossing's stamp) if that arm state says still, dropped if it
  // says moving. A jump above the moving threshold is emitted at once.
  const Vec6 jump2 = (Vec6() << 0.0, 0.0, 0.0, 0.0, 2.0 * nitinol().force_scale_n, 0.0).finished();
  const Vec6 jump5 = (Vec6() << 0.0, 0.0, 0.0, 0.0, 5.0 * nitinol().force_scale_n, 0.0).finished();
  auto run = [&](const Vec6& jump, bool arm_state_says_moving, std::vector<int>* at,
                 std::vector<std::int64_t>* stamps) {
    CollisionDetector d(nitinol());  // θ = 1, θ_moving = 3
    std::int64_t state_stamp = 0;
    for (int k = 0; k < 100; ++k) {
      const std::int64_t t = k * 10 * kMs;
      MotionHint h;
      h.arm_moving = k >= 52 && arm_state_says_moving;  // flag for the arm state at k = 52
      if (k % 2 == 0) state_stamp = t - 10 * kMs;       // 50 Hz, published after the samples
      h.state_stamp_ns = state_stamp;
      if (auto e = d.update(ps(t, k >= 50 ? jump : Vec6::Zero()), h)) {
        at->push_back(k);
        stamps->push_back(e->stamp_ns);
      }
    }
  };
  std::vector<int> at;
  std::vector<std::int64_t> stamps;
  run(jump2, false, &at, &stamps);
  ASSERT_EQ(at.size(), 1U);
  EXPECT_GT(at[0], 50);                 // emitted late...
  EXPECT_LE(at[0], 52);                 // ...by at most the arm-state period
  EXPECT_EQ(stamps[0], 50 * 10 * kMs);  // ...stamped with the crossing sample
  at.clear();
  stamps.clear();
  run(jump2, true, &at, &stamps);
  EXPECT_TRUE(at.empty());  // the motion may explain a jump below θ_moving
  at.clear();
  stamps.clear();
  run(jump5, true, &at, &stamps);
  ASSERT_EQ(at.size(), 1U);
  EXPECT_EQ(at[0], 50);  // beyond θ_moving: no waiting
}

TEST(CollisionDetector, HeldCrossingIsEmittedAfterMaxHold) {
  CollisionConfig c = nitinol();
  c.max_hold_s = 0.05;
  CollisionDetector d(c);
  const Vec6 jump = (Vec6() << 0.0, 0.0, 0.0, 0.0, 2.0 * c.force_scale_n, 0.0).finished();
  MotionHint h;
  h.state_stamp_ns = 0;  // arm states stopped arriving
  int at = -1;
  for (int k = 0; k < 100 && at < 0; ++k)
    if (d.update(ps(k * 10 * kMs, k >= 50 ? jump : Vec6::Zero()), h)) at = k;
  EXPECT_EQ(at, 56);  // first sample more than 50 ms after the crossing at k = 50
}

TEST(CollisionDetector, NoFalseAlarmOnNoiseAndSlowDrift) {
  CollisionDetector d(nitinol());
  Stream st;
  for (int k = 0; k < 60000; ++k) {  // 1 kHz, 60 s, slow drift 0.05 N/s
    const Vec6 drift = Vec6::Constant(0.05 * k * 1e-3);
    EXPECT_FALSE(d.update(ps(k * kMs, st.at(drift)))) << k;
  }
}

TEST(CollisionDetector, ArmMotionExplainedByPredictionOrLargerThreshold) {
  Stream st;
  // Fast arm motion: the wrench ramps by 0.2 N (≈ 2.4 units) within 50 ms.
  const Vec6 rate = (Vec6() << 0.0, 0.0, 0.0, 4.0, 0.0, 0.0).finished();  // N/s
  {
    CollisionDetector d(nitinol());
    int events = 0;
    for (int k = 0; k < 100; ++k) events += d.update(ps(k * 10 * kMs, st.at(rate * k * 0.01))) ? 1 : 0;
    EXPECT_GE(events, 1);  // unexplained: detected
  }
  {
    CollisionDetector d(nitinol());
    for (int k = 0; k < 100; ++k) {
      MotionHint h;
      h.arm_moving = true;
      h.predicted_delta = rate * 0.01;  // J⁻¹ δb per sample
      EXPECT_FALSE(d.update(ps(k * 10 * kMs, st.at(rate * k * 0.01)), h)) << k;
    }
  }
  {
    CollisionDetector d(nitinol());
    MotionHint h;
    h.arm_moving = true;  // no model prediction: the larger threshold applies
    for (int k = 0; k < 100; ++k) EXPECT_FALSE(d.update(ps(k * 10 * kMs, st.at(rate * k * 0.01)), h)) << k;
  }
  {
    // A collision during explained motion is still seen.
    CollisionDetector d(nitinol());
    int events = 0;
    for (int k = 0; k < 100; ++k) {
      MotionHint h;
      h.arm_moving = true;
      h.predicted_delta = rate * 0.01;
      const Vec6 hit = k >= 60 ? (Vec6() << 0, 0, 0.3, 0, 0, 0).finished() : Vec6::Zero();  // 4.5 units
      events += d.update(ps(k * 10 * kMs, st.at(rate * k * 0.01 + hit)), h) ? 1 : 0;
    }
    EXPECT_EQ(events, 1);
  }
}

TEST(CollisionDetector, NoiseRelativeThresholdFollowsTheSensorsNoise) {
  // Two sensors, 10× apart in noise. With z = 6 the threshold settles at z·σ_e, σ_e the RMS of
  // |e| = |w(t) − w(t − 50 ms)| (normalised): √(Σ_i 2σ_i²) for white noise σ_i per axis.
  CollisionConfig c = nitinol();
  c.threshold = 0.3;  // floor
  c.threshold_moving = 0.6;
  c.noise_sigmas = 6.0;
  c.noise_warmup_samples = 200;
  const Vec6 step = (Vec6() << 0.0, 0.0, 0.0, 0.0, 0.16, 0.0).finished();  // 0.16 N ≈ 1.95 units
  for (double sigma : {0.002, 0.02}) {                                     // N·m and N per axis
    CollisionDetector d(c);
    Stream st;
    st.noise = std::normal_distribution<double>(0.0, sigma);
    const double expected_sigma_e = std::sqrt(2.0 * 3.0 *
                                              (sigma * sigma / (c.torque_scale_nm * c.torque_scale_nm) +
                                               sigma * sigma / (c.force_scale_n * c.force_scale_n)));
    int events = 0;
    int warmup_events = 0;
    for (int k = 0; k < 6000; ++k) {  // 60 s at 100 Hz: a big step during warm-up, a step at 50 s
      const std::int64_t t = k * 10 * kMs;
      Vec6 extra = Vec6::Zero();
      if (k >= 100 && k < 150) extra(3) = 1.0;  // 1 N ≈ 12 units, before warm-up ends (200)
      if (k >= 5000) extra += step;
      const auto e = d.update(ps(t, st.at(extra)));
      if (e && k < 200) ++warmup_events;
      if (e && k >= 200 && k < 5000) ++events;
      if (k == 4999) {
        EXPECT_NEAR(d.noise_rms(), expected_sigma_e, 0.2 * expected_sigma_e) << sigma;
        EXPECT_NEAR(d.current_threshold(), std::max(c.threshold, 6.0 * d.noise_rms()), 1e-12);
      }
      if (k == 5000) {
        if (sigma < 0.01) {
          EXPECT_TRUE(e) << "1.95 units against θ ≈ " << d.current_threshold();
        } else {
          EXPECT_FALSE(e) << "1.95 units against θ ≈ " << d.current_threshold();
        }
      }
    }
    EXPECT_EQ(warmup_events, 0) << "no event before the noise is known";
    EXPECT_EQ(events, 0) << "false alarms on noise, σ = " << sigma;
  }
  c.noise_sigmas = -1.0;
  EXPECT_TRUE(c.validate());
  c.noise_sigmas = 6.0;
  c.noise_time_s = 0.0;
  EXPECT_TRUE(c.validate());
}

TEST(CollisionDetector, MotionThatJustEndedKeepsTheMovingThreshold) {
  // The arm moves (no prediction) and stops; the wire is at rest afterwards. The jump over the
  // 50 ms window right after the stop still spans the motion (≈ 2.4 units < threshold_moving)
  // and must not be judged with the arm-still threshold (1 unit).
  Stream st;
  const Vec6 rate = (Vec6() << 0.0, 0.0, 0.0, 4.0, 0.0, 0.0).finished();  // N/s
  CollisionDetector d(nitinol());
  int events = 0;
  Vec6 w = Vec6::Zero();
  for (int k = 0; k < 100; ++k) {
    const bool moving = k >= 20 && k < 40;
    if (moving) w += rate * 0.01;
    MotionHint h;
    h.arm_moving = moving;
    events += d.update(ps(k * 10 * kMs, st.at(w)), h) ? 1 : 0;
  }
  EXPECT_EQ(events, 0);
  // Once the window has passed the motion, the still threshold applies again.
  const Vec6 hit = (Vec6() << 0, 0, 0, 0.0, 0.15, 0.0).finished();  // ≈ 1.8 units
  for (int k = 100; k < 110; ++k) events += d.update(ps(k * 10 * kMs, st.at(w + hit))) ? 1 : 0;
  EXPECT_EQ(events, 1);
}

TEST(CollisionDetector, IgnoresFlaggedSamples) {
  CollisionDetector d(nitinol());
  Stream st;
  for (int k = 0; k < 100; ++k) {
    Vec6 w = st.at(Vec6::Zero());
    std::uint32_t flags = 0;
    if (k % 10 == 5) {
      w(3) += 5.0;
      flags = kFlagSpike;
    }
    if (k % 10 == 7) {
      w(0) = std::nan("");
      flags = kFlagNonFinite;
    }
    EXPECT_FALSE(d.update(ps(k * 10 * kMs, w, flags))) << k;
  }
}

TEST(CollisionDetector, RearmsAfterHoldoff) {
  CollisionConfig c = nitinol();
  c.holdoff_s = 0.5;
  CollisionDetector d(c);
  Stream st;
  int events = 0;
  Vec6 extra = Vec6::Zero();
  for (int k = 0; k < 300; ++k) {  // 100 Hz; steps at 0.5 s, 0.7 s (in hold-off) and 2.0 s
    if (k == 50 || k == 70 || k == 200) extra(5) += 0.3;
    events += d.update(ps(k * 10 * kMs, st.at(extra))) ? 1 : 0;
  }
  EXPECT_EQ(events, 2);
  EXPECT_THROW(CollisionDetector(CollisionConfig::for_wire(0.0, 1.0)), std::invalid_argument);
}

// ---------------------------------------------------------------- model monitor
Pose offset_pose(double trans_m, double rot_rad) {
  return geometry::make_pose(geometry::exp_so3(Vec3(0, 0, rot_rad)), Vec3(0.5 + trans_m, 0.1, 0.0));
}

TEST(ModelMonitor, SustainedResidualRaisesOnceAndClears) {
  ModelMonitorConfig c;
  c.translation_threshold_m = 0.02;
  c.rotation_threshold_rad = 0.1;
  c.sustain_s = 1.0;
  c.clear_s = 0.5;
  ModelMonitor m(c);
  const Pose measured = offset_pose(0.0, 0.0);
  int raised = 0, cleared = 0;
  std::int64_t t = 0;
  auto run = [&](double seconds, const Pose& predicted) {
    for (int k = 0; k < static_cast<int>(seconds * 100); ++k, t += 10 * kMs) {
      const auto r = m.update(t, predicted, measured);
      EXPECT_TRUE(r.valid);
      raised += r.raised;
      cleared += r.cleared;
    }
  };
  run(1.0, offset_pose(0.005, 0.01));  // small residual
  EXPECT_FALSE(m.alarm());
  const auto r = m.update(t, offset_pose(0.03, 0.0), measured);
  EXPECT_NEAR(r.translation_m, 0.03, 1e-12);
  EXPECT_NEAR(r.rotation_rad, 0.0, 1e-12);
  EXPECT_TRUE(r.above);
  run(0.8, offset_pose(0.03, 0.0));  // above for 0.8 s: not yet
  EXPECT_FALSE(m.alarm());
  run(0.5, offset_pose(0.0, 0.15));  // rotation above: the timer continues → alarm at 1 s
  EXPECT_TRUE(m.alarm());
  EXPECT_EQ(raised, 1);
  run(2.0, offset_pose(0.03, 0.0));
  EXPECT_EQ(raised, 1);  // one event per episode
  run(0.3, offset_pose(0.001, 0.0));
  EXPECT_TRUE(m.alarm());  // below for 0.3 s < clear_s
  run(0.5, offset_pose(0.001, 0.0));
  EXPECT_FALSE(m.alarm());
  EXPECT_EQ(cleared, 1);
}

TEST(ModelMonitor, InterruptionsRestartTheTimer) {
  ModelMonitor m;  // sustain 1 s, max_gap 0.5 s
  const Pose measured = offset_pose(0.0, 0.0);
  std::int64_t t = 0;
  for (int k = 0; k < 300; ++k, t += 10 * kMs) {
    // Above for 0.9 s, one sample below, repeat: never sustained.
    const bool dip = (k % 91) == 90;
    m.update(t, offset_pose(dip ? 0.0 : 0.05, 0.0), measured);
    EXPECT_FALSE(m.alarm()) << k;
  }
  m.reset();
  t = 0;
  m.update(t, offset_pose(0.05, 0.0), measured);
  t += 600 * kMs;  // gap longer than max_gap_s
  m.update(t, offset_pose(0.05, 0.0), measured);
  t += 500 * kMs;
  EXPECT_FALSE(m.update(t, offset_pose(0.05, 0.0), measured).alarm);  // only 0.5 s since the gap
  Pose bad = measured;
  bad.translation().x() = std::nan("");
  EXPECT_FALSE(m.update(t, bad, measured).valid);
  EXPECT_THROW(ModelMonitor(ModelMonitorConfig{0.0, 0.02, 1, 1, 0.8, 0.5}), std::invalid_argument);
}

}  // namespace
}  // namespace ftwire::sensing
