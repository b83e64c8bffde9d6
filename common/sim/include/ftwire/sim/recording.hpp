#pragma once
/// @file Recording of (sensed wrench, markers, ground truth) from the simulator in-process, for
/// the calibration procedure (`ftwire calibrate --sim`), the shape-accuracy table and tests.
/// Part of the simulator (it drives a sim::World) that feeds the robot-side sensing pipeline:
/// header-only (interface target ftwire::sim_recording = ftwire::sim + ftwire::sensing), so
/// neither library depends on the other.
///
/// The arm walks through random stable configurations: from the current model wrench a, a step
/// δâ (normalised, rod/metric.hpp: τ̂ = τL/c2, f̂ = fL²/c2) uniform in a ball of radius
/// `step_hat`, clamped to the box |τ̂| ≤ max_torque_hat, |f̂| ≤ max_force_hat, is accepted when
/// the gravity-free nominal model predicts a stable, non-singular, self-contact-free wire at a'
/// and at the half-way state, with the tip at distance in [min_reach, max_reach]·L from the base
/// (the same test idea as identification/excitation.hpp). The world is then commanded to the
/// model's tip pose b = q(L; a'); the simulator itself (gravity, rest curvature, arm noise,
/// snaps) decides the real configuration. At rest the pipeline's output is averaged, and so is
/// each marker of the mocap frame with the most visible markers over the frames of that time
/// (nearest-neighbour matching: the frames are unordered), which divides the marker noise — and
/// the scatter of the shape fit's wrench — by about √average.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/wire_params.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sim/rng.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::sim {

struct SimWalkOptions {
  double max_torque_hat = 3.0;  ///< box on |τ̂_i| (τ̂ = τ L / c2)
  double max_force_hat = 10.0;  ///< box on |f̂_i| (f̂ = f L² / c2)
  double step_hat = 2.5;        ///< radius of one random step in â
  double min_reach = 0.35;      ///< tip distance from the base ≥ this · L
  double max_reach = 0.95;      ///< tip distance from the base ≤ this · L
  int attempts = 200;           ///< draws per pose before giving up
};

struct SimRecordOptions {
  int samples = 100;              ///< configurations to record
  int average = 20;               ///< sensor samples (and mocap frames) averaged at rest per configuration
  double marker_match_m = 0.005;  ///< a frame's point is averaged into the nearest marker within this, m
  double settle_s = 0.3;          ///< wait after the arm stopped before averaging, s
  double tick_s = 0.01;           ///< world step, s
  double max_move_s = 20;         ///< give up waiting for the arm after this long, s
  std::uint64_t seed = 1;         ///< random walk seed (the world has its own)
  SimWalkOptions walk;
};

/// One recorded configuration.
struct SimRecord {
  /// raw: mean pipeline output at rest (wire frame, N·m, N); markers: base wire frame, m.
  sensing::CalibrationRecord record;
  Vec6 last = Vec6::Zero();         ///< the last single valid pipeline output at rest (wire frame)
  int valid = 0;                    ///< valid pipeline samples in the mean
  Vec6 truth_a = Vec6::Zero();      ///< true base wrench (equilibrium + contact), base wire frame
  std::vector<Vec3> truth_points;   ///< true centreline, base wire frame, t_k = k·L/(m−1)
  Pose truth_b = Pose::Identity();  ///< true tip pose
  bool stable = true;
  bool in_contact = false;
};

struct SimRecordResult {
  bool ok = false;
  std::string error;  ///< one line when !ok
  std::vector<SimRecord> records;
  int commands_refused = 0;
  int timeouts = 0;   ///< arm did not stop within max_move_s
  int snaps = 0;      ///< snap events seen
  int failures = 0;   ///< solver failures seen
  int unsettled = 0;  ///< configurations dropped: the truth changed while averaging
};

namespace detail {

inline bool predicted_ok(const rod::WireParams& p, const Vec6& a, const SimWalkOptions& w, Pose* tip) {
  if (rod::is_singular(p, a)) return false;
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.stability = true;
  fo.self_intersection = true;
  const rod::ForwardResult r = rod::forward(p, a, fo);
  if (!r.ok || !r.stable || r.singular || r.self_intersecting) return false;
  const double d = r.tip.translation().norm();
  if (d < w.min_reach * p.L || d > w.max_reach * p.L) return false;
  if (tip != nullptr) *tip = r.tip;
  return true;
}

/// Mean position of each marker of `reference` over `frames` (unordered, some markers missing):
/// a point of a frame counts for the reference marker it is nearest to if closer than `match_m`
/// (markers sit centimetres apart, the noise is a fraction of a millimetre).
inline std::vector<Vec3> average_markers(const sim::MarkerFrame& reference,
                                         const std::vector<sim::MarkerFrame>& frames, double match_m) {
  std::vector<Vec3> sum(reference.points.size(), Vec3::Zero());
  std::vector<int> count(reference.points.size(), 0);
  for (const auto& f : frames) {
    for (const auto& p : f.points) {
      std::size_t best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < reference.points.size(); ++i) {
        const double d = (reference.points[i] - p).norm();
        if (d < best_d) {
          best_d = d;
          best = i;
        }
      }
      if (best_d < match_m) {
        sum[best] += p;
        ++count[best];
      }
    }
  }
  std::vector<Vec3> out;
  out.reserve(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i)
    out.push_back(count[i] > 0 ? Vec3(sum[i] / count[i]) : reference.points[i]);
  return out;
}

/// Next random-walk state from a (see the header); nothing after `attempts` draws.
inline std::optional<std::pair<Vec6, Pose>> next_pose(const rod::WireParams& p, const Vec6& a,
                                                      const SimWalkOptions& w, sim::Rng& rng) {
  const Vec6 a_hat = rod::normalise(p, a);
  for (int k = 0; k < w.attempts; ++k) {
    Vec6 dir;
    for (int i = 0; i < 6; ++i) dir(i) = rng.normal();
    if (!(dir.norm() > 1e-12)) continue;
    // Uniform in the 6-ball: radius ∝ U^(1/6).
    const double r = w.step_hat * std::pow(rng.uniform(), 1.0 / 6.0);
    Vec6 n = a_hat + r * dir.normalized();
    for (int i = 0; i < 3; ++i) n(i) = std::clamp(n(i), -w.max_torque_hat, w.max_torque_hat);
    for (int i = 3; i < 6; ++i) n(i) = std::clamp(n(i), -w.max_force_hat, w.max_force_hat);
    const Vec6 a_new = rod::denormalise(p, n);
    Pose tip;
    if (!predicted_ok(p, a_new, w, &tip)) continue;
    if (!predicted_ok(p, 0.5 * (a + a_new), w, nullptr)) continue;
    return std::make_pair(a_new, tip);
  }
  return std::nullopt;
}

}  // namespace detail

/// Sensing pipeline matching the simulator's sensor mounting: frame from
/// `sensor.wire_in_sensor`, gripper weight (mass, cog), tare bias = the sensor's bias (tared
/// before grasping), no filter, spike test on, no calibration.
inline sensing::PipelineConfig pipeline_config_for(const sim::FtSensorConfig& sensor,
                                                   const Vec3& gravity_world) {
  sensing::PipelineConfig c;
  const Pose sensor_in_wire = sensor.wire_in_sensor.inverse();
  c.frame.R_wire_sensor = sensor_in_wire.linear();
  c.frame.p_wire_sensor = sensor_in_wire.translation();
  c.gravity.enabled = sensor.gripper_mass > 0.0;
  c.gravity.mass_kg = sensor.gripper_mass;
  c.gravity.cog_m = sensor.gripper_cog;
  c.gravity.gravity_world = gravity_world;
  c.tare.bias = sensor.bias;
  c.filter.type = sensing::FilterType::kNone;
  c.filter.rate_hz = sensor.rate_hz;
  c.calibration.source = sensing::CalibrationConfig::Source::kNone;
  return c;
}

/// Deterministic part of the simulator's sensor followed by the pipeline, for ground truth:
/// the map a (true wire wrench, base wire frame) → pipeline output w (wire frame) with noise,
/// drift and spikes off but cross-talk, non-linearity and bias kept (`gravity_wire`: g in the
/// base wire frame). The ideal linear calibration at a0 is G = (∂h/∂a)⁻¹, o = a0 − G·h(a0).
inline Vec6 sensed_without_noise(const sim::FtSensorConfig& sensor, const sensing::PipelineConfig& pipeline,
                                 const Mat3& R_world_wire, const Vec3& gravity_wire, const Vec6& a) {
  sim::FtSensorConfig s = sensor;
  s.noise_std.setZero();
  s.drift_std.setZero();
  s.spike_probability = 0.0;
  sim::FtSensor ft(s, 1);
  const sim::WrenchSample x = ft.sample(a, gravity_wire, 0);
  sensing::PipelineConfig pc = pipeline;
  pc.faults.spike_enabled = false;
  pc.filter.type = sensing::FilterType::kNone;
  sensing::Pipeline p(pc);
  p.set_base_orientation(R_world_wire);
  sensing::WrenchSample w;
  w.stamp_ns = 1;
  w.sequence = 1;
  w.wrench = x.wrench;
  return p.process(w).wrench;
}

/// Drives `world` through `options.samples` random stable configurations and records them,
/// feeding every sensor sample through `pipeline` (orientation from the world's base pose).
/// `model` is the gravity-free nominal model used to choose the poses.
inline SimRecordResult record_sim(sim::World& world, sensing::Pipeline& pipeline,
                                  const rod::WireParams& model, const SimRecordOptions& o) {
  SimRecordResult res;
  if (o.samples < 1 || o.average < 1 || !(o.tick_s > 0.0) || !(o.settle_s >= 0.0) || !(o.max_move_s > 0.0)) {
    res.error = "sim recording: samples, average, tick_s, max_move_s must be > 0 and settle_s >= 0";
    return res;
  }
  if (auto e = model.validate()) {
    res.error = "sim recording: model: " + *e;
    return res;
  }
  sim::Rng rng(o.seed, 0x5e5);
  const Pose base_in_world = world.ground_truth().base_in_world;
  const Pose world_to_base = base_in_world.inverse();
  pipeline.set_base_orientation(base_in_world.linear());
  std::uint64_t seq = 0;
  std::vector<sensing::ProcessedSample> out;
  auto step = [&]() {
    world.step(o.tick_s);
    for (const auto& s : world.take_wrench_samples()) {
      sensing::WrenchSample w;
      w.stamp_ns = s.stamp_ns;
      w.sequence = ++seq;
      w.wrench = s.wrench;
      out.push_back(pipeline.process(w));
    }
    for (const auto& e : world.take_events()) {
      if (e.type == sim::EventType::kSnap) ++res.snaps;
      if (e.type == sim::EventType::kSolverFailure) ++res.failures;
      if (e.type == sim::EventType::kCommandRefused) ++res.commands_refused;
    }
  };

  // Walk state: the model wrench of the last commanded configuration (starts at the truth).
  Vec6 a = world.ground_truth().a_equilibrium;
  if (!detail::predicted_ok(model, a, o.walk, nullptr)) {
    // The gravity-loaded start may be outside the walk's limits for the model: start from a
    // mildly bent, stable configuration instead.
    a = rod::denormalise(model, (Vec6() << 0.0, 0.5, -1.0, 0.5, 1.0, 2.0).finished());
  }
  const auto max_move_steps = static_cast<int>(std::ceil(o.max_move_s / o.tick_s));
  const auto settle_steps = static_cast<int>(std::ceil(o.settle_s / o.tick_s));
  const std::int64_t period = std::max<std::int64_t>(
      1,
      world.config().sensor.rate_hz > 0 ? static_cast<std::int64_t>(1e9 / world.config().sensor.rate_hz) : 1);
  int consecutive_failures = 0;
  while (static_cast<int>(res.records.size()) < o.samples) {
    auto next = detail::next_pose(model, a, o.walk, rng);
    if (!next) {
      // Stuck (e.g. at a corner of the box): restart the walk from a known mild configuration.
      a = rod::denormalise(model, (Vec6() << 0.0, 0.5, -1.0, 0.5, 1.0, 2.0).finished());
      if (++consecutive_failures > 20) {
        res.error = "sim recording: no stable configuration found for the random walk (check the model)";
        return res;
      }
      continue;
    }
    consecutive_failures = 0;
    const sim::CommandResult cr = world.command(next->second);
    if (!cr.accepted) continue;  // counted from the event
    a = next->first;
    int k = 0;
    for (; k < max_move_steps; ++k) {
      step();
      if (!world.arm_state().moving) break;
    }
    if (k == max_move_steps) ++res.timeouts;
    for (int i = 0; i < settle_steps; ++i) step();
    out.clear();
    std::vector<sim::MarkerFrame> frames;
    world.take_marker_frames();
    // Average `average` samples at rest (time for them plus one period).
    const auto need_ns = static_cast<double>(o.average) * static_cast<double>(period);
    const std::int64_t t0 = world.time_ns();
    const int snaps_before = res.snaps;
    const Vec6 a_before = world.ground_truth().a;
    while (static_cast<double>(world.time_ns() - t0) < need_ns) step();
    // Not at rest after all (a late snap, the arm still creeping): not a usable record.
    if (res.snaps != snaps_before || (world.ground_truth().a - a_before).norm() > 1e-9 ||
        world.arm_state().moving) {
      ++res.unsettled;
      continue;
    }
    for (auto& f : world.take_marker_frames()) frames.push_back(std::move(f));
    SimRecord r;
    Vec6 sum = Vec6::Zero();
    for (const auto& s : out) {
      if (!sensing::is_valid(s.flags) || !s.wrench.allFinite()) continue;
      sum += s.wrench;
      r.last = s.wrench;
      ++r.valid;
    }
    if (r.valid == 0 || frames.empty()) continue;
    r.record.index = static_cast<std::int64_t>(res.records.size());
    r.record.raw = sum / r.valid;
    const auto best = std::max_element(frames.begin(), frames.end(), [](const auto& x, const auto& y) {
      return x.points.size() < y.points.size();
    });
    r.record.markers = detail::average_markers(*best, frames, o.marker_match_m);
    for (auto& p : r.record.markers) p = world_to_base * p;
    const sim::GroundTruth gt = world.ground_truth();
    r.truth_a = gt.a;
    r.truth_points = gt.points;
    r.truth_b = gt.b;
    r.stable = gt.stable;
    r.in_contact = gt.in_contact;
    res.records.push_back(std::move(r));
  }
  res.ok = true;
  return res;
}

}  // namespace ftwire::sim
