#pragma once
/// @file Deterministic pseudo-random numbers for the swarm: xoshiro256** seeded by splitmix64.
///
/// Why not <random>: std::uniform_real_distribution is implementation-defined, so the same seed
/// could give different swarms on another standard library. The generator is common/random's
/// random::Xoshiro256 (the project's one implementation); this class adds a normal deviate that
/// keeps no cached value, so the whole state is the 4 words of `state()`, saved with the
/// estimator so a restarted service continues the exact same sequence.
#include <array>
#include <cstdint>

#include "ftwire/random/xoshiro.hpp"

namespace ftwire::identification {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : g_(seed) {}
  /// Next 64 random bits.
  std::uint64_t next() { return g_.next(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return g_.uniform(); }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, no cached second value so the state is just `state()`).
  double normal();

  [[nodiscard]] const std::array<std::uint64_t, 4>& state() const { return g_.state(); }
  void set_state(const std::array<std::uint64_t, 4>& s) { g_.set_state(s); }

 private:
  random::Xoshiro256 g_;
};

}  // namespace ftwire::identification
