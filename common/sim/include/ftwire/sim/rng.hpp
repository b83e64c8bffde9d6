#pragma once
/// @file Deterministic random numbers for the simulator (and, through Xoshiro256, for every
/// seeded component of the project: common/identification's swarm uses the same generator).
///
/// xoshiro256** seeded through splitmix64, normal deviates by Box–Muller. Implemented here
/// (not std::normal_distribution, whose output is library-specific) so a seed gives the same
/// stream on every platform and compiler: lockstep runs are reproducible bit for bit.
#include <array>
#include <cstdint>

namespace ftwire::sim {

/// The raw generator: xoshiro256** (Blackman & Vigna 2018) with its 4-word state filled by
/// splitmix64 from a 64-bit seed. Fully specified, so a state saved to a file continues the same
/// sequence on any platform. The single implementation of the project's seeded generator.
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

class Rng {
 public:
  /// Seeds the state from `seed` and a stream id (independent streams for sensor, mocap, arm…).
  explicit Rng(std::uint64_t seed = 1, std::uint64_t stream = 0);

  /// Next raw 64-bit value.
  std::uint64_t next() { return g_.next(); }
  /// Uniform in [0, 1).
  double uniform() { return g_.uniform(); }
  /// Standard normal N(0, 1).
  double normal();
  /// Normal N(mean, sigma²); sigma = 0 returns mean without consuming randomness.
  double normal(double mean, double sigma);
  /// True with probability p (p ≤ 0: never, consumes nothing).
  bool bernoulli(double p);
  /// Uniform integer in [0, n) (n > 0).
  std::uint64_t below(std::uint64_t n);

 private:
  Xoshiro256 g_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace ftwire::sim
