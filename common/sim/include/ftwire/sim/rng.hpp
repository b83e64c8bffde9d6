#pragma once
/// @file Deterministic random numbers for the simulator, on the project's one generator
/// (random::Xoshiro256, common/random, which identification's swarm uses too).
///
/// xoshiro256** seeded through splitmix64, normal deviates by Box–Muller. Implemented here
/// (not std::normal_distribution, whose output is library-specific) so a seed gives the same
/// stream on every platform and compiler: lockstep runs are reproducible bit for bit.
#include <array>
#include <cstdint>

#include "ftwire/random/xoshiro.hpp"

namespace ftwire::sim {

/// The project's one generator (common/random).
using random::Xoshiro256;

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
