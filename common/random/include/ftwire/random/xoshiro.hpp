#pragma once
/// @file The project's one seeded pseudo-random generator: xoshiro256** (Blackman & Vigna 2018)
/// with its 4-word state filled by splitmix64 from a 64-bit seed.
///
/// Why not <random>: std::uniform_real_distribution and std::normal_distribution are
/// implementation-defined, so the same seed could give another stream on another standard
/// library. This one is fully specified, so a seed (or a saved state) continues the same
/// sequence on any platform: lockstep simulations and restarted estimators are reproducible.
#include <array>
#include <cstdint>

namespace ftwire::random {

class Xoshiro256 {
 public:
  explicit Xoshiro256(std::uint64_t seed = 1);
  /// Next raw 64-bit value.
  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  [[nodiscard]] const std::array<std::uint64_t, 4>& state() const { return s_; }
  void set_state(const std::array<std::uint64_t, 4>& s) { s_ = s; }

 private:
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace ftwire::random
