#pragma once
/// @file Simulated datasets (`ftwire dataset --sim`, issue #14 item 4): the in-process simulator
/// in lockstep walks the second gripper through random stable configurations within reach, and
/// every `stride`-th mocap frame becomes one row of the recording layout (dataset/row_layout.hpp)
/// — the same rows `ftwire record` writes from the bus, plus the simulator's truth.
///
/// The walk is the one of recording.hpp (detail::next_pose: a random step in the normalised wire
/// state, accepted when the gravity-free nominal model predicts a stable, non-singular,
/// self-contact-free wire within [min_reach, max_reach]·L; the world is commanded to that
/// model's tip pose and its own physics — weight, rest curvature, arm noise, snaps — decides the
/// real configuration). Unlike the calibration recording it does not stop and average: rows are
/// taken while the arm moves at its limited speed (quasi-static), as the thesis recorded its
/// 26 k robot samples, so one world step (one mocap period) costs one row.
///
/// Per row: the wire-frame wrench is the sensing pipeline's latest valid output (the simulator's
/// sensor: noise, bias, cross-talk, quadratic term, spikes; pipeline without calibration, flagged
/// samples skipped — state_flags = UNCALIBRATED), the raw sensor-frame sample, the mocap frame
/// (noise, occlusions, shuffled; ordered by the marker pipeline), the arm state, and the truth
/// columns `true_tau_x … true_f_z` (total base wrench), `true_b_x … true_b_qz` (true tip pose),
/// `true_stable`. Deterministic for (world config, options): no wall clock.
///
/// Header-only: target ftwire::sim_dataset (ftwire::sim_recording + ftwire::dataset).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/dataset/row_assembler.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/sim/recording.hpp"

namespace ftwire::sim {

struct SimDatasetOptions {
  int samples = 1000;      ///< rows to produce
  int stride = 1;          ///< one row every `stride` mocap frames
  std::uint64_t seed = 1;  ///< the walk's random stream (the world has its own seed)
  double max_move_s = 20;  ///< a waypoint not reached after this long is abandoned, s
  SimWalkOptions walk;

  /// One line naming the first bad field, nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const {
    if (samples < 1) return "samples must be >= 1";
    if (stride < 1) return "stride must be >= 1";
    if (!(max_move_s > 0.0)) return "max_move_s must be > 0";
    return std::nullopt;
  }
};

struct SimDatasetResult {
  bool ok = false;
  std::string error;  ///< one line when !ok (rows before it were handed to the sink)
  int rows = 0;
  int waypoints = 0;       ///< commands accepted
  int refused = 0;         ///< commands the arm refused (reach, workspace)
  int abandoned = 0;       ///< waypoints not reached within max_move_s
  int snaps = 0;           ///< snap events
  int failures = 0;        ///< solver failures (the arm stopped; the walk goes on)
  int unordered = 0;       ///< rows whose markers the pipeline could not order (kept as received)
  double simulated_s = 0;  ///< simulated time walked, s
};

/// The truth columns appended to the layout.
inline std::vector<std::string> sim_truth_columns() {
  return {"true_tau_x", "true_tau_y", "true_tau_z", "true_f_x",  "true_f_y",  "true_f_z",  "true_b_x",
          "true_b_y",   "true_b_z",   "true_b_qw",  "true_b_qx", "true_b_qy", "true_b_qz", "true_stable"};
}

/// A row for the sink; a returned error stops the walk (e.g. the disk is full).
using DatasetRowSink = std::function<std::optional<std::string>(const std::vector<double>& row)>;

/// Walks `world` (lockstep, one step per mocap period) and hands `options.samples` rows of
/// `layout` (whose `extra` must be sim_truth_columns()) to `sink`; `progress(rows)` after each.
/// `pipeline`: the robot-side sensing pipeline matching the world's sensor
/// (pipeline_config_for); `model`: the gravity-free nominal model that chooses the waypoints.
inline SimDatasetResult walk_sim_dataset(World& world, sensing::Pipeline& pipeline,
                                         const rod::WireParams& model, const dataset::Layout& layout,
                                         const SimDatasetOptions& o, const DatasetRowSink& sink,
                                         const std::function<void(int)>& progress = {}) {
  SimDatasetResult res;
  if (auto e = o.validate()) {
    res.error = "sim dataset: " + *e;
    return res;
  }
  if (auto e = model.validate()) {
    res.error = "sim dataset: model: " + *e;
    return res;
  }
  if (layout.extra != sim_truth_columns()) {
    res.error = "sim dataset: the layout's extra columns must be sim_truth_columns()";
    return res;
  }
  dataset::RowAssembler assembler(layout, dataset::Trigger::kMarkers);
  sim::Rng rng(o.seed, 0xda7a);
  const Pose base_in_world = world.ground_truth().base_in_world;
  const Pose world_to_base = base_in_world.inverse();
  pipeline.set_base_orientation(base_in_world.linear());
  const double tick = 1.0 / world.config().mocap.rate_hz;
  const auto max_move_steps = static_cast<int>(std::ceil(o.max_move_s / tick));
  const Vec6 mild = rod::denormalise(model, (Vec6() << 0.0, 0.5, -1.0, 0.5, 1.0, 2.0).finished());
  Vec6 a = world.ground_truth().a_equilibrium;
  if (!detail::predicted_ok(model, a, o.walk, nullptr)) a = mild;

  std::uint64_t seq = 0;
  int frames = 0;
  int move_steps = 0;
  bool have_goal = false;
  int stuck = 0;
  int refused_in_a_row = 0;
  while (res.rows < o.samples) {
    if (!have_goal || !world.arm_state().moving || move_steps >= max_move_steps) {
      if (have_goal && move_steps >= max_move_steps) ++res.abandoned;
      auto next = detail::next_pose(model, a, o.walk, rng);
      if (!next) {
        a = mild;  // stuck at a corner of the box: restart from a known mild configuration
        if (++stuck > 20) {
          res.error = "sim dataset: no stable configuration found for the random walk (check the model)";
          return res;
        }
        continue;
      }
      stuck = 0;
      if (!world.command(next->second).accepted) {
        ++res.refused;
        if (++refused_in_a_row > 1000) {
          res.error = "sim dataset: the arm refused 1000 waypoints in a row (reach or workspace)";
          return res;
        }
        have_goal = false;
        continue;
      }
      refused_in_a_row = 0;
      a = next->first;
      have_goal = true;
      move_steps = 0;
      ++res.waypoints;
    }
    world.step(tick);
    ++move_steps;
    for (const auto& s : world.take_wrench_samples()) {
      assembler.on_raw_wrench({s.stamp_ns, s.wrench});
      sensing::WrenchSample w;
      w.stamp_ns = s.stamp_ns;
      w.sequence = ++seq;
      w.wrench = s.wrench;
      const sensing::ProcessedSample p = pipeline.process(w);
      if (!sensing::is_valid(p.flags) || !p.wrench.allFinite()) continue;
      (void)assembler.on_wire_state({p.stamp_ns, p.wrench, estimation::wire_flags::kUncalibrated, seq});
    }
    for (const auto& e : world.take_events()) {
      if (e.type == sim::EventType::kSnap) ++res.snaps;
      if (e.type == sim::EventType::kSolverFailure) ++res.failures;
    }
    const sim::ArmState arm = world.arm_state();
    for (auto& f : world.take_marker_frames()) {
      if (frames++ % o.stride != 0 || res.rows >= o.samples) continue;
      assembler.on_arm({f.stamp_ns, base_in_world, base_in_world * arm.b, arm.b, arm.moving});
      dataset::MarkerSample m;
      m.stamp_ns = f.stamp_ns;
      m.ordered = false;
      m.points.reserve(f.points.size());
      for (const auto& p : f.points) m.points.push_back(world_to_base * p);
      auto row = assembler.on_markers(m);
      if (!row) continue;
      const sim::GroundTruth gt = world.ground_truth();
      const std::size_t off = layout.extra_offset();
      for (int i = 0; i < 6; ++i) (*row)[off + static_cast<std::size_t>(i)] = gt.a(i);
      const Eigen::Quaterniond q(gt.b.linear());
      const double tb[7] = {
          gt.b.translation().x(), gt.b.translation().y(), gt.b.translation().z(), q.w(), q.x(), q.y(), q.z()};
      for (std::size_t i = 0; i < 7; ++i) (*row)[off + 6 + i] = tb[i];
      (*row)[off + 13] = gt.stable ? 1.0 : 0.0;
      if ((*row)[dataset::Layout::kMarkersOrder] == 0.0) ++res.unordered;
      if (auto e = sink(*row)) {
        res.error = *e;
        return res;
      }
      ++res.rows;
      if (progress) progress(res.rows);
    }
  }
  res.simulated_s = 1e-9 * static_cast<double>(world.time_ns());
  res.ok = true;
  return res;
}

}  // namespace ftwire::sim
