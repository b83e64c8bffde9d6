#pragma once
/// @file Motion capture of the wire: V markers at fixed arc lengths, noisy, unordered, sometimes
/// missing.
///
/// Each frame: marker k sits on the centreline at s_k = fraction_k·L; it is occluded
/// independently with probability `occlusion_probability`; the visible ones get isotropic
/// Gaussian noise N(0, σ²) per axis (σ = 0.2 mm default, a calibrated optical system) and are
/// shuffled (the system does not know which marker is which). Positions in the WORLD frame.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sim/rng.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

struct MocapConfig {
  int markers = 11;                     ///< V
  std::vector<double> arc_fractions;    ///< s_k/L in [0, 1]; empty = k/(V−1)
  double noise_std = 0.0002;            ///< per axis, m
  double occlusion_probability = 0.02;  ///< per marker per frame
  double rate_hz = 100.0;               ///< frame rate, Hz
  bool shuffle = true;                  ///< unordered output

  [[nodiscard]] std::optional<std::string> validate() const;
  /// s_k/L actually used (arc_fractions or the uniform default).
  [[nodiscard]] std::vector<double> fractions() const;
};

struct MarkerFrame {
  std::int64_t stamp_ns = 0;
  std::vector<Vec3> points;  ///< visible markers, world frame, m, in random order
};

class Mocap {
 public:
  Mocap(const MocapConfig& config, std::uint64_t seed);
  /// One frame from the centreline `shape` (base wire frame, uniformly spaced in arc length from
  /// 0 to L, at least 2 points; linear interpolation between them) and the base pose in the world.
  MarkerFrame sample(const std::vector<Vec3>& shape, const Pose& base_in_world, std::int64_t stamp_ns);
  /// True marker positions (base wire frame, ordered) for the same shape.
  [[nodiscard]] std::vector<Vec3> true_markers(const std::vector<Vec3>& shape) const;
  [[nodiscard]] std::int64_t period_ns() const;
  [[nodiscard]] const MocapConfig& config() const { return config_; }

 private:
  MocapConfig config_;
  std::vector<double> fractions_;
  Rng rng_;
};

}  // namespace ftwire::sim
