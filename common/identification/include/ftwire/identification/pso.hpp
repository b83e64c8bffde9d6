#pragma once
/// @file Particle swarm optimisation on the unit cube, seeded, incremental, with re-seeding.
///
/// Constriction-factor PSO (Clerc & Kennedy 2002: w = 0.7298, c_p = c_g = 1.49618) with a global
/// topology. Positions live in [0,1]^d (Parameterisation maps them to θ). Incremental use: the
/// objective changes whenever samples arrive, so refresh() re-scores the personal bests on the
/// current objective before more iterations are taken; nothing else is reset, so the swarm
/// keeps what it learned. A particle whose personal best has not improved for
/// `stagnation_limit` iterations (and that does not hold the global best) is re-seeded
/// uniformly at random: this is the guard against the swarm collapsing into a local minimum.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "ftwire/identification/rng.hpp"

namespace ftwire::identification {

struct PsoOptions {
  int particles = 20;             ///< swarm size
  int iterations_per_update = 6;  ///< swarm iterations per Estimator::update()
  int initial_iterations = 25;    ///< iterations of the first update of a fresh swarm (cold start)
  /// Cold start (Estimator): before the first iteration the cost is evaluated on a
  /// grid_c × grid_L grid over (c, L) on the isotropic manifold c1 = c2 = c3 = c (log-spaced over
  /// the bounds), using at most the first 10 samples, and the best half of the swarm is placed
  /// at the best distinct grid points. Why: the cost's basin around the truth is narrow (±10-20 %
  /// in L and c) against a box two decades wide, and blind uniform seeding misses it; the
  /// dominant parameters are the overall stiffness and L, and c1/c2, c3/c2 are O(1) for real
  /// wires. 0 disables.
  int grid_c = 24;
  int grid_L = 16;
  double inertia = 0.7298;     ///< w
  double cognitive = 1.49618;  ///< c_p (pull to the personal best)
  double social = 1.49618;     ///< c_g (pull to the global best)
  double max_velocity = 0.25;  ///< per-axis speed limit, unit-cube lengths per iteration
  int stagnation_limit = 8;    ///< iterations without personal improvement before re-seed
  double improvement = 1e-9;   ///< relative decrease that counts as an improvement
};

struct Particle {
  Eigen::VectorXd x;       ///< position in [0,1]^d
  Eigen::VectorXd v;       ///< velocity, unit-cube lengths per iteration
  Eigen::VectorXd best_x;  ///< personal best position
  double best_cost = 0.0;  ///< objective at best_x (+inf if the model failed there)
  int stagnant = 0;        ///< iterations since best_cost last improved
};

/// Objective on the unit cube: returns +inf where it cannot be evaluated.
using UnitObjective = std::function<double(const Eigen::VectorXd& u)>;

class Swarm {
 public:
  Swarm() = default;
  /// Places `opt.particles` particles: the first at `centre` (if given, e.g. a prior), the
  /// rest by a randomised Latin hypercube in [0,1]^d (every axis stratified), velocities
  /// uniform in ±max_velocity/2. Costs are not evaluated until refresh().
  Swarm(int dimension, const PsoOptions& opt, Rng& rng, const Eigen::VectorXd* centre = nullptr);

  /// Re-scores every personal best on the current objective (call after the data changed).
  void refresh(const UnitObjective& f);
  /// One PSO iteration: velocity/position update, evaluation, personal/global best update,
  /// re-seeding of stagnant particles. Returns the number of particles re-seeded.
  int step(const UnitObjective& f, Rng& rng);
  /// Offers an externally refined point (the LM optimum) to the swarm: it replaces the personal
  /// best of the global-best particle if it is better.
  void offer(const Eigen::VectorXd& u, double cost);

  [[nodiscard]] bool empty() const { return particles_.empty(); }
  [[nodiscard]] int best_index() const;
  [[nodiscard]] const Eigen::VectorXd& best_x() const { return particles_[best_index()].best_x; }
  [[nodiscard]] double best_cost() const { return particles_[best_index()].best_cost; }
  [[nodiscard]] const std::vector<Particle>& particles() const { return particles_; }
  [[nodiscard]] std::vector<Particle>& particles() { return particles_; }
  [[nodiscard]] const PsoOptions& options() const { return opt_; }
  void set_options(const PsoOptions& opt) { opt_ = opt; }

 private:
  void reseed(Particle& p, Rng& rng) const;
  PsoOptions opt_{};
  std::vector<Particle> particles_;
};

}  // namespace ftwire::identification
