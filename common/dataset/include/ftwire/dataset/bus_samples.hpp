#pragma once
/// @file What a recording keeps of each stream on the bus, as plain library types (no DDS):
/// `ftwire record` converts the DDS messages to these, the in-process simulator walk
/// (sim/dataset_walk.hpp) fills them directly. Stamps are ns on the publisher's clock (the
/// message header; the simulator's own clock in lockstep).
#include <cstdint>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::dataset {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// WireState (rt/wire/ft): the processed wrench a = (τ, f) in the BASE WIRE frame, N·m and N;
/// calibrated when the sensing pipeline has a calibration (flags lack UNCALIBRATED).
struct WireStateSample {
  std::int64_t stamp_ns = 0;
  Vec6 a = Vec6::Zero();
  std::uint32_t flags = 0;  ///< WireState.flags bitmask (0 = good)
  std::uint64_t seq = 0;
};

/// Raw wrench (rt/wire/ft_raw): the sensor's output in the SENSOR frame, torque first, N·m and N.
struct RawWrenchSample {
  std::int64_t stamp_ns = 0;
  Vec6 wrench = Vec6::Zero();
};

/// ArmState (rt/wire/arm_state): both grippers' wire frames in the world and b (second in base).
struct ArmSample {
  std::int64_t stamp_ns = 0;
  Pose base_world = Pose::Identity();
  Pose second_world = Pose::Identity();
  Pose b = Pose::Identity();
  bool moving = false;
};

/// MarkerSet (rt/wire/markers): marker positions in the BASE WIRE frame, m; `ordered` = along the
/// wire from the base (else the recorder orders them, estimation/marker_pipeline.hpp).
struct MarkerSample {
  std::int64_t stamp_ns = 0;
  std::vector<Vec3> points;
  bool ordered = false;
};

/// WireShape (rt/wire/shape): the estimated centreline (BASE WIRE frame, m) and, per point, the
/// standard deviation of the estimate (m; empty when the estimator does not publish it).
struct ShapeSample {
  std::int64_t stamp_ns = 0;
  std::vector<Vec3> points;
  std::vector<double> point_std;
  bool stable = false;
  std::uint64_t source_sequence = 0;
};

}  // namespace ftwire::dataset
