#include "ftwire/identification/pso.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace ftwire::identification {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

Swarm::Swarm(int dimension, const PsoOptions& opt, Rng& rng, const Eigen::VectorXd* centre) : opt_(opt) {
  const int n = std::max(opt.particles, 1);
  particles_.resize(static_cast<std::size_t>(n));
  // Randomised Latin hypercube: along each axis the n particles occupy the n strata once.
  Eigen::MatrixXd X(dimension, n);
  std::vector<int> perm(static_cast<std::size_t>(n));
  for (int k = 0; k < dimension; ++k) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) {  // Fisher–Yates with our own generator (portable)
      const int j = static_cast<int>(rng.next() % static_cast<std::uint64_t>(i + 1));
      std::swap(perm[static_cast<std::size_t>(i)], perm[static_cast<std::size_t>(j)]);
    }
    for (int i = 0; i < n; ++i) X(k, i) = (perm[static_cast<std::size_t>(i)] + rng.uniform()) / n;
  }
  for (int i = 0; i < n; ++i) {
    Particle& p = particles_[static_cast<std::size_t>(i)];
    p.x = (i == 0 && centre != nullptr) ? Eigen::VectorXd(centre->cwiseMax(0.0).cwiseMin(1.0))
                                        : Eigen::VectorXd(X.col(i));
    p.v.resize(dimension);
    for (int k = 0; k < dimension; ++k) p.v[k] = rng.uniform(-0.5, 0.5) * opt.max_velocity;
    p.best_x = p.x;
    p.best_cost = kInf;
    p.stagnant = 0;
  }
}

int Swarm::best_index() const {
  int best = 0;
  for (int i = 1; i < static_cast<int>(particles_.size()); ++i) {
    if (particles_[static_cast<std::size_t>(i)].best_cost <
        particles_[static_cast<std::size_t>(best)].best_cost) {
      best = i;
    }
  }
  return best;
}

void Swarm::refresh(const UnitObjective& f) {
  for (Particle& p : particles_) p.best_cost = f(p.best_x);
}

void Swarm::reseed(Particle& p, Rng& rng) const {
  for (int k = 0; k < p.x.size(); ++k) {
    p.x[k] = rng.uniform();
    p.v[k] = rng.uniform(-0.5, 0.5) * opt_.max_velocity;
  }
  p.best_x = p.x;
  p.best_cost = kInf;  // its next evaluated position becomes its personal best
  p.stagnant = 0;
}

int Swarm::step(const UnitObjective& f, Rng& rng) {
  if (particles_.empty()) return 0;
  const int g = best_index();
  const Eigen::VectorXd gbest = particles_[static_cast<std::size_t>(g)].best_x;  // synchronous topology
  for (Particle& p : particles_) {
    for (int k = 0; k < p.x.size(); ++k) {
      const double r1 = rng.uniform();
      const double r2 = rng.uniform();
      double v = opt_.inertia * p.v[k] + opt_.cognitive * r1 * (p.best_x[k] - p.x[k]) +
                 opt_.social * r2 * (gbest[k] - p.x[k]);
      v = std::clamp(v, -opt_.max_velocity, opt_.max_velocity);
      double x = p.x[k] + v;
      if (x < 0.0 || x > 1.0) {  // absorbing walls: stop on the face, lose that velocity
        x = std::clamp(x, 0.0, 1.0);
        v = 0.0;
      }
      p.x[k] = x;
      p.v[k] = v;
    }
    const double cost = f(p.x);
    if (cost < p.best_cost - opt_.improvement * std::abs(p.best_cost) ||
        (p.best_cost == kInf && cost < kInf)) {
      p.best_x = p.x;
      p.best_cost = cost;
      p.stagnant = 0;
    } else {
      if (cost < p.best_cost) {  // tiny improvement: keep the point, still counts as stagnant
        p.best_x = p.x;
        p.best_cost = cost;
      }
      ++p.stagnant;
    }
  }
  const int g_after = best_index();
  int reseeded = 0;
  for (int i = 0; i < static_cast<int>(particles_.size()); ++i) {
    Particle& p = particles_[static_cast<std::size_t>(i)];
    if (i != g_after && p.stagnant >= opt_.stagnation_limit) {
      reseed(p, rng);
      ++reseeded;
    }
  }
  return reseeded;
}

void Swarm::offer(const Eigen::VectorXd& u, double cost) {
  if (particles_.empty()) return;
  Particle& p = particles_[static_cast<std::size_t>(best_index())];
  if (cost < p.best_cost) {
    p.best_x = u.cwiseMax(0.0).cwiseMin(1.0);
    p.best_cost = cost;
    p.stagnant = 0;
  }
}

}  // namespace ftwire::identification
