#include "ftwire/sim/rng.hpp"

#include <cmath>
#include <numbers>

namespace ftwire::sim {
Rng::Rng(std::uint64_t seed, std::uint64_t stream) : g_(seed ^ (0xd1b54a32d192ed03ULL * (stream + 1))) {}

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double th = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(th);
  has_spare_ = true;
  return r * std::cos(th);
}

double Rng::normal(double mean, double sigma) { return sigma == 0.0 ? mean : mean + sigma * normal(); }

bool Rng::bernoulli(double p) { return p > 0.0 && uniform() < p; }

std::uint64_t Rng::below(std::uint64_t n) { return n == 0 ? 0 : next() % n; }

}  // namespace ftwire::sim
