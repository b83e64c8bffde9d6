#pragma once
/// @file Deterministic pseudo-random numbers: xoshiro256** seeded by splitmix64.
///
/// Why not <random>: std::uniform_real_distribution is implementation-defined, so the same seed
/// could give different swarms on another standard library. This generator is fully specified,
/// and its 4-word state is saved with the estimator so a restarted service continues the exact
/// same sequence.
#include <array>
#include <cstdint>

namespace ftwire::identification {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1);
  /// Next 64 random bits.
  std::uint64_t next();
  /// Uniform in [0, 1) with 53 random bits.
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box–Muller, no cached second value so the state is just `state()`).
  double normal();

  [[nodiscard]] const std::array<std::uint64_t, 4>& state() const { return s_; }
  void set_state(const std::array<std::uint64_t, 4>& s) { s_ = s; }

 private:
  std::array<std::uint64_t, 4> s_{};
};

}  // namespace ftwire::identification
