#pragma once
/// @file Plain sample types shared by the drivers and the processing steps (no DDS here).
///
/// Wrench convention (DESIGN.md §3): w = (τ, f), torque first, N·m then N. The frame of a
/// wrench depends on the stage that produced it and is stated on every field.
#include <cstdint>

#include "ftwire/geometry/types.hpp"

namespace ftwire::sensing {

using geometry::Mat3;
using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// One reading of a force/torque sensor as delivered by a driver.
struct WrenchSample {
  /// Time of the measurement, ns. Drivers stamp with their clock (default: system clock, the
  /// epoch of builtin_interfaces/Time); the sim driver passes the publisher's stamp through.
  std::int64_t stamp_ns = 0;
  /// Source sequence number (RDT sequence for Net F/T); strictly increasing in a driver's output.
  std::uint64_t sequence = 0;
  /// (τ, f) in the SENSOR frame, N·m and N, before any processing.
  Vec6 wrench = Vec6::Zero();
  /// Flag bitmask (flags.hpp) set by the driver (gap, malformed, device status, ...).
  std::uint32_t flags = 0;
  /// Raw device status word (Net F/T RDT status; 0 = healthy). 0 for sources without one.
  std::uint32_t device_status = 0;
};

/// A sample after the processing pipeline: the wire state `a` plus everything that was flagged.
struct ProcessedSample {
  std::int64_t stamp_ns = 0;   ///< copied from the input sample, ns
  std::uint64_t sequence = 0;  ///< copied from the input sample
  /// Wire state a = (τ, f) in the base gripper's WIRE frame (origin at the wire's base point,
  /// x along the tangent), N·m and N: tared, gravity-compensated, transformed, calibrated and
  /// filtered. For a sample flagged kNonFinite it may hold NaN.
  Vec6 wrench = Vec6::Zero();
  /// The input (τ, f) in the SENSOR frame as received, N·m and N (for logging and replay).
  Vec6 raw = Vec6::Zero();
  std::uint32_t flags = 0;          ///< flag bitmask (flags.hpp), OR of all stages
  std::uint8_t saturated_axes = 0;  ///< bit i set: raw axis i (τx,τy,τz,fx,fy,fz) saturated
};

}  // namespace ftwire::sensing
