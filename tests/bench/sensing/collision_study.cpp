/// collision_study: tuning of the collision detector of ftwire-shape (sensing/collision_detector.hpp)
/// on the simulator's obstacle contacts. In-process, lockstep: sim::World (gravity on, raw sensor
/// with noise, drift and spikes, a post in the workspace) → sensing pipeline (service settings:
/// mounting, gripper weight, tare bias, Butterworth 20 Hz at 100 Hz, spike test) → a grid of
/// detectors, fed exactly like ftwire-shape feeds its one: valid samples only, the arm's `moving`
/// flag from an ArmState published every 20 ms (truth_rate_hz 50) AFTER that tick's wrench
/// samples, no motion prediction.
///
/// The arm walks through random stable configurations (sim/recording.hpp), pausing a
/// random 0.2–2 s at each; some straight-line motions hit the post (the simulator stops the arm
/// and adds the contact wrench), most do not; after a hit the arm goes back to where that motion
/// started. Arm positioning noise off (as in the demo).
///
/// Per detector configuration:
///   - detection delay = detector event stamp − the simulator's collision onset (ms), for the
///     first event within [onset − 20 ms, onset + 1 s]; median / p90 / max and missed count;
///   - false alarms = events outside every contact episode [onset − 20 ms, clear + 1 s] and not
///     within 1 s after a snap (snaps are real wrench jumps, counted separately), per hour of
///     collision-free simulated time; how many of them fell in the first 40 ms of a motion
///     while the ArmState flag still said "still" (the late-flag case).
///
/// Usage: collision_study [--minutes M] [--preset NAME] [--seed S] [--post X,Y] [--preload N]
///        [--stiffness N/m] [--max-force N]   (contact model of the simulator, sim/world.hpp;
///        defaults 0.05 N, 200 N/m, 2 N)
/// (post: vertical cylinder, radius 20 mm, 0.6 m tall, axis at (X·L, Y·L) in the base wire
/// frame; default 0.3, 0.3: clear of the initial shape, hit by about a third of the motions)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/collision/scene.hpp"
#include "ftwire/control/motion_jacobian.hpp"
#include "ftwire/sensing/collision_detector.hpp"
#include "ftwire/sensing/motion_alignment.hpp"
#include "ftwire/sim/recording.hpp"

namespace {
namespace sensing = ftwire::sensing;
namespace sim = ftwire::sim;
using ftwire::geometry::Pose;
using ftwire::geometry::Vec3;
using ftwire::geometry::Vec6;

/// Where a detector's motion prediction comes from.
enum class Prediction { kNone, kWeightless, kLoaded };

struct Variant {
  sensing::CollisionConfig config;
  bool use_state_stamp = true;  ///< hint carries the arm state's stamp (late-flag handling)
  Prediction prediction = Prediction::kNone;
  std::vector<std::int64_t> events;
  std::vector<bool> event_still_flag_in_motion;  ///< event while the flag said still but the arm moved
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1));
  return v[i];
}

}  // namespace

int main(int argc, char** argv) {
  double minutes = 30.0;
  std::string preset = "nitinol-2mm-820";
  std::uint64_t seed = 1;
  double post_x = 0.3;
  double post_y = 0.3;
  std::optional<double> preload, stiffness, max_force;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--minutes")) {
      minutes = std::atof(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--preset")) {
      preset = argv[i + 1];
    } else if (!std::strcmp(argv[i], "--post")) {
      if (std::sscanf(argv[i + 1], "%lf,%lf", &post_x, &post_y) != 2) {
        std::fprintf(stderr, "collision_study: --post X,Y (fractions of L)\n");
        return 2;
      }
    } else if (!std::strcmp(argv[i], "--preload")) {
      preload = std::atof(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--stiffness")) {
      stiffness = std::atof(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--max-force")) {
      max_force = std::atof(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--seed")) {
      seed = static_cast<std::uint64_t>(std::atoll(argv[i + 1]));
    } else {
      std::fprintf(
          stderr,
          "usage: collision_study [--minutes M] [--preset NAME] [--seed S] [--post X,Y] [--preload N] "
          "[--stiffness N/m] [--max-force N]\n");
      return 2;
    }
  }
  if (!(minutes > 0.0)) {
    std::fprintf(stderr, "collision_study: --minutes must be > 0\n");
    return 2;
  }
  sim::WorldConfig wc = sim::WorldConfig::from_preset(preset);
  wc.seed = seed;
  wc.arm.max_linear_speed = 0.15;  // the demo's arm speeds
  wc.arm.max_angular_speed = 1.0;
  if (preload) wc.contact.preload = *preload;
  if (stiffness) wc.contact.stiffness = *stiffness;
  if (max_force) wc.contact.max_force = *max_force;
  if (auto e = wc.validate()) {
    std::fprintf(stderr, "collision_study: %s\n", e->c_str());
    return 2;
  }
  wc.arm.position_noise_std = 0.0;  // as the demo: a retreat returns exactly to a free pose
  wc.arm.rotation_noise_std = 0.0;
  const double L = wc.wire.L;
  sim::World world(wc);
  // A vertical post (cylinder) beside the wire's usual region: hit by a minority of the random
  // motions.
  ftwire::collision::Scene scene;
  scene.name = "post";
  scene.obstacles.push_back(ftwire::collision::Obstacle::cylinder(
      "post", 0.02, 0.6, Pose(Eigen::Translation3d(post_x * L, post_y * L, 0.0))));
  world.set_scene(scene);
  world.step(0.01);
  if (world.ground_truth().in_contact) {
    std::fprintf(stderr, "collision_study: the initial wire touches the post; move it (--post X,Y)\n");
    return 2;
  }

  sensing::PipelineConfig pc = sim::pipeline_config_for(wc.sensor, wc.gravity);
  pc.filter.type = sensing::FilterType::kButterworth2;
  pc.filter.cutoff_hz = 20.0;
  pc.filter.rate_hz = wc.sensor.rate_hz;
  sensing::Pipeline pipeline(pc);
  pipeline.set_base_orientation(wc.base_in_world.linear());

  ftwire::rod::WireParams model;
  model.c = wc.wire.c;
  model.L = wc.wire.L;
  model.radius = wc.wire.radius;

  // Detector grid.
  std::vector<Variant> variants;
  for (double window : {0.05, 0.1}) {
    for (int k : {1, 3, 5}) {
      for (double th : {2.0, 3.0, 4.0, 6.0}) {
        for (double thm : {3.0, 4.0, 6.0, 8.0}) {
          if (thm < th) continue;
          Variant v;
          v.config = sensing::CollisionConfig::for_wire(model.c(1), model.L);
          v.config.window_s = window;
          v.config.average_samples = k;
          v.config.threshold = th;
          v.config.threshold_moving = thm;
          variants.push_back(v);
        }
      }
    }
  }
  // With the arm's motion predicted (sensing/motion_alignment.hpp, J from the weightless or the
  // gravity-loaded model): the still threshold applies during motion too. Fixed thresholds, and
  // noise-relative ones (z·σ_e over a floor).
  for (Prediction pred : {Prediction::kWeightless, Prediction::kLoaded}) {
    for (int k : {1, 3}) {
      for (double th : {0.8, 1.0, 1.5, 2.0, 3.0}) {
        Variant v;
        v.config = sensing::CollisionConfig::for_wire(model.c(1), model.L);
        v.config.average_samples = k;
        v.config.threshold = th;
        v.config.threshold_moving = 2.0 * th;
        v.prediction = pred;
        variants.push_back(v);
      }
    }
  }
  for (Prediction pred : {Prediction::kNone, Prediction::kLoaded}) {
    for (int k : {1, 3}) {
      for (double z : {4.0, 5.0, 6.0, 8.0}) {
        for (double floor : {0.8, 1.0}) {
          Variant v;
          v.config = sensing::CollisionConfig::for_wire(model.c(1), model.L);
          v.config.average_samples = k;
          v.config.threshold = floor;
          v.config.threshold_moving = 2.0 * floor;
          v.config.noise_sigmas = z;
          v.prediction = pred;
          variants.push_back(v);
        }
      }
    }
  }
  // Lower thresholds without a prediction (late-flag hold on), for comparison.
  for (const auto& [th, thm] :
       std::vector<std::pair<double, double>>{{1.0, 2.0}, {1.0, 3.0}, {1.5, 3.0}, {1.5, 4.5}}) {
    for (int k : {1, 3}) {
      Variant v;
      v.config = sensing::CollisionConfig::for_wire(model.c(1), model.L);
      v.config.average_samples = k;
      v.config.threshold = th;
      v.config.threshold_moving = thm;
      variants.push_back(v);
    }
  }
  // The service's current defaults without the late-flag handling, for comparison.
  {
    Variant v;
    v.config = sensing::CollisionConfig::for_wire(model.c(1), model.L);
    v.use_state_stamp = false;
    variants.push_back(v);
  }

  std::vector<sensing::CollisionDetector> detectors;
  detectors.reserve(variants.size());
  for (const auto& v : variants) detectors.emplace_back(v.config);

  const double tick = 0.01;
  const auto arm_period_ticks = 2;  // ArmState every 20 ms
  bool flag_moving = false;
  std::int64_t flag_stamp = 0;
  std::int64_t motion_start_ns = -1;
  std::vector<std::int64_t> onsets, clears, snaps, motion_starts;
  std::vector<std::pair<std::int64_t, std::int64_t>> episodes;
  // One aligner per model; J whenever the arm moves.
  sensing::MotionAlignmentConfig mac;
  mac.filter = pc.filter;  // the prediction lags like the filtered measurement
  sensing::MotionAligner aligner_weightless(mac), aligner_loaded(mac);
  // J at the model's equilibrium for the arm's pose (control/motion_jacobian.hpp).
  ftwire::control::MotionJacobian jacobian_loaded(model, {wc.wire.rho_a, world.gravity_base()});
  ftwire::control::MotionJacobian jacobian_weightless(model, {});
  Vec6 last_a = Vec6::Zero();
  bool have_a = false;
  bool prev_state_moving = false;
  long j_failures = 0;
  auto feed = [&](std::size_t i, const sensing::ProcessedSample& ps, const sensing::MotionHint& hint) {
    if (auto ev = detectors[i].update(ps, hint)) {
      variants[i].events.push_back(ev->stamp_ns);
      const bool in_late = motion_start_ns >= 0 && ev->stamp_ns >= motion_start_ns &&
                           ev->stamp_ns < motion_start_ns + 40'000'000;
      variants[i].event_still_flag_in_motion.push_back(in_late);
    }
  };
  auto feed_aligned = [&](Prediction pred, const std::vector<sensing::AlignedSample>& out) {
    for (const auto& r : out)
      for (std::size_t i = 0; i < variants.size(); ++i)
        if (variants[i].prediction == pred) feed(i, r.sample, r.hint);
  };
  std::vector<sensing::AlignedSample> aligned;

  std::uint64_t seq = 0;
  long ticks = 0;
  long samples = 0;
  sim::Rng rng(seed, 77);
  Vec6 a_walk = world.ground_truth().a_equilibrium;
  const auto end_ns = static_cast<std::int64_t>(minutes * 60e9);
  const auto t_wall = std::chrono::steady_clock::now();
  bool was_moving = false;
  std::int64_t contact_since = -1;
  sim::SimWalkOptions walk;
  int retreats = 0;
  std::vector<double> contact_hat;  // |normalised contact wrench| at each onset

  auto step = [&]() {
    world.step(tick);
    ++ticks;
    const bool moving_now = world.arm_state().moving;
    if (moving_now && !was_moving) {
      motion_start_ns = world.time_ns() - static_cast<std::int64_t>(tick * 1e9);
      motion_starts.push_back(motion_start_ns);
    }
    was_moving = moving_now;
    for (const auto& e : world.take_events()) {
      if (e.type == sim::EventType::kCollision) {
        onsets.push_back(e.stamp_ns);
        const Vec6 cw = world.ground_truth().contact_wrench;
        contact_hat.push_back((Vec6() << cw.head<3>() / (model.c(1) / model.L),
                               cw.tail<3>() / (model.c(1) / (model.L * model.L)))
                                  .finished()
                                  .norm());
        contact_since = e.stamp_ns;
      } else if (e.type == sim::EventType::kCollisionCleared) {
        clears.push_back(e.stamp_ns);
        if (contact_since >= 0) episodes.emplace_back(contact_since, e.stamp_ns);
        contact_since = -1;
      } else if (e.type == sim::EventType::kSnap) {
        snaps.push_back(e.stamp_ns);
      }
    }
    for (const auto& s : world.take_wrench_samples()) {
      ++samples;
      sensing::WrenchSample w;
      w.stamp_ns = s.stamp_ns;
      w.sequence = ++seq;
      w.wrench = s.wrench;
      const sensing::ProcessedSample ps = pipeline.process(w);
      if (!sensing::is_valid(ps.flags) || !ps.wrench.allFinite()) continue;  // ftwire-shape drops them
      last_a = ps.wrench;
      have_a = true;
      for (std::size_t i = 0; i < variants.size(); ++i) {
        if (variants[i].prediction != Prediction::kNone) continue;
        sensing::MotionHint hint;
        hint.arm_moving = flag_moving;
        if (variants[i].use_state_stamp) hint.state_stamp_ns = flag_stamp;
        feed(i, ps, hint);
      }
      aligned.clear();
      aligner_weightless.add_sample(ps, aligned);
      feed_aligned(Prediction::kWeightless, aligned);
      aligned.clear();
      aligner_loaded.add_sample(ps, aligned);
      feed_aligned(Prediction::kLoaded, aligned);
    }
    if (ticks % arm_period_ticks == 0) {  // ArmState after this tick's samples
      const sim::ArmState as = world.arm_state();
      flag_moving = as.moving;
      flag_stamp = world.time_ns();
      for (Prediction pred : {Prediction::kWeightless, Prediction::kLoaded}) {
        sensing::ArmMotionState st;
        st.stamp_ns = flag_stamp;
        st.b = as.b;
        st.moving = as.moving;
        auto& mj = pred == Prediction::kLoaded ? jacobian_loaded : jacobian_weightless;
        if (have_a && (as.moving || prev_state_moving)) {
          st.jacobian = mj.at(as.b, last_a);
          if (!st.jacobian) ++j_failures;
        } else {
          mj.reset();
        }
        aligned.clear();
        (pred == Prediction::kLoaded ? aligner_loaded : aligner_weightless).add_arm_state(st, aligned);
        feed_aligned(pred, aligned);
      }
      prev_state_moving = as.moving;
    }
  };

  while (world.time_ns() < end_ns) {
    auto next = sim::detail::next_pose(model, a_walk, walk, rng);
    if (!next) {
      a_walk = ftwire::rod::denormalise(model, (Vec6() << 0.0, 0.5, -1.0, 0.5, 1.0, 2.0).finished());
      continue;
    }
    const Pose b_start = world.arm_state().b;
    if (!world.command(next->second).accepted) continue;
    const Vec6 a_start = a_walk;
    a_walk = next->first;
    auto move_and_dwell = [&]() {
      for (int k = 0; k < 2000 && world.time_ns() < end_ns; ++k) {
        step();
        if (!world.arm_state().moving) break;
      }
      const int dwell = 20 + static_cast<int>(rng.below(181));  // 0.2–2 s at rest
      for (int k = 0; k < dwell && world.time_ns() < end_ns; ++k) step();
    };
    move_and_dwell();
    if (world.ground_truth().in_contact) {
      // Hit the post: back to where this motion started (collision-free), as an operator would.
      ++retreats;
      if (world.command(b_start).accepted) move_and_dwell();
      a_walk = a_start;
    }
  }
  if (contact_since >= 0) episodes.emplace_back(contact_since, world.time_ns());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall).count();
  const double sim_s = 1e-9 * static_cast<double>(world.time_ns());

  // Collision-free time: total minus each episode widened by [−20 ms, +1 s].
  double busy = 0.0;
  for (const auto& [a, b] : episodes) busy += 1e-9 * static_cast<double>(b - a) + 1.02;
  const double free_h = std::max(1e-9, (sim_s - busy) / 3600.0);
  std::printf(
      "collision study: preset %s, contact preload %.2f N stiffness %.0f N/m max %.1f N, %.1f simulated min "
      "in %.0f s wall (%ld ticks, %ld sensor samples), %zu "
      "motions, %zu contacts (%zu episodes, %d retreats), %zu snaps, collision-free %.2f h\n",
      preset.c_str(), wc.contact.preload, wc.contact.stiffness, wc.contact.max_force, sim_s / 60.0, wall,
      ticks, samples, motion_starts.size(), onsets.size(), episodes.size(), retreats, snaps.size(), free_h);
  std::printf("model J failures (no prediction for that interval): %ld\n", j_failures);
  std::printf("contact wrench at onset, normalised |(tau L/c2, f L^2/c2)|: median %.2f, p90 %.2f, max %.2f\n",
              percentile(contact_hat, 0.5), percentile(contact_hat, 0.9), percentile(contact_hat, 1.0));
  std::printf("%6s %2s %5s %5s %4s %5s %3s | %7s %7s %7s %6s | %6s %8s %6s %6s | %5s %5s\n", "win_ms", "k",
              "th", "th_mv", "hold", "pred", "z", "d50_ms", "d90_ms", "dmax_ms", "missed", "FA", "FA_per_h",
              "FA_lat", "snapA", "sig_e", "th_now");
  for (const auto& v : variants) {
    std::vector<double> delays;
    int missed = 0;
    for (const auto onset : onsets) {
      std::optional<std::int64_t> first;
      for (const auto t : v.events) {
        if (t >= onset - 20'000'000 && t <= onset + 1'000'000'000) {
          first = t;
          break;
        }
      }
      if (first) {
        delays.push_back(1e-6 * static_cast<double>(*first - onset));
      } else {
        ++missed;
      }
    }
    int fa = 0, fa_late = 0, snap_alarms = 0;
    for (std::size_t i = 0; i < v.events.size(); ++i) {
      const auto t = v.events[i];
      bool in_episode = false;
      for (const auto& [a, b] : episodes)
        in_episode = in_episode || (t >= a - 20'000'000 && t <= b + 1'000'000'000);
      if (in_episode) continue;
      bool after_snap = false;
      for (const auto s : snaps) after_snap = after_snap || (t >= s - 20'000'000 && t <= s + 1'000'000'000);
      if (after_snap) {
        ++snap_alarms;
        continue;
      }
      ++fa;
      if (v.event_still_flag_in_motion[i]) ++fa_late;
    }
    const char* pred = v.prediction == Prediction::kNone     ? "none"
                       : v.prediction == Prediction::kLoaded ? "load"
                                                             : "rod";
    const auto& det = detectors[static_cast<std::size_t>(&v - variants.data())];
    std::printf(
        "%6.0f %2d %5.1f %5.1f %4s %5s %3.0f | %7.0f %7.0f %7.0f %6d | %6d %8.2f %6d %6d | %5.2f %5.2f\n",
        v.config.window_s * 1e3, v.config.average_samples, v.config.threshold, v.config.threshold_moving,
        v.use_state_stamp ? "yes" : "no", pred, v.config.noise_sigmas, percentile(delays, 0.5),
        percentile(delays, 0.9), percentile(delays, 1.0), missed, fa, fa / free_h, fa_late, snap_alarms,
        det.noise_rms(), det.current_threshold());
  }
  return 0;
}
