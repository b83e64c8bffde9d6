#pragma once
/// @file Online estimator of η = (c1, c2, c3, L): PSO over the box, LM on the best particle.
///
/// Typical online use (the service): add_sample() as samples arrive, update() at a fixed rate or
/// after each new sample, publish estimate() when it is ok(); persist with save_state() after
/// each update. Offline: identify().
///
/// One update() = data check → refresh the swarm on the current samples → `iterations_per_update`
/// PSO iterations (`initial_iterations` for a fresh swarm) → LM from the best `lm.starts`
/// distinct personal bests (the previous optimum is one of them while it stays best), lowest cost
/// wins → the LM optimum is offered back to the swarm → uncertainty → converged rule. Everything
/// is a deterministic function of (config, seed, samples, update sequence).
#include <array>
#include <optional>
#include <span>
#include <vector>

#include "ftwire/identification/bounds.hpp"
#include "ftwire/identification/config.hpp"
#include "ftwire/identification/estimate.hpp"
#include "ftwire/identification/pso.hpp"
#include "ftwire/identification/rng.hpp"
#include "ftwire/identification/sample.hpp"

namespace ftwire::identification {

/// Complete mutable state of an Estimator (what save_state() writes).
struct EstimatorState {
  EstimatorConfig config{};
  std::vector<Sample> samples;      ///< oldest first
  std::vector<Particle> particles;  ///< empty until the first update with enough data
  std::array<std::uint64_t, 4> rng{};
  Estimate estimate{};  ///< latest
  Estimate previous{};  ///< the one before (for the converged rule)
  int updates = 0;
};

class Estimator {
 public:
  /// Throws std::invalid_argument with config.validate()'s message if the config is invalid.
  explicit Estimator(const EstimatorConfig& config);
  /// Restores a saved state (see persistence.hpp). Throws std::invalid_argument if the config
  /// is invalid or the particles do not match its dimension.
  explicit Estimator(EstimatorState state);

  /// Validates and stores a sample (dropping the oldest beyond max_samples). Returns the reason
  /// it was rejected (sample not stored) or nothing.
  std::optional<std::string> add_sample(const Sample& s);
  /// One incremental update on the stored samples (see file comment). Returns estimate().
  const Estimate& update();
  /// Latest estimate (status kNoUpdate before the first update()).
  [[nodiscard]] const Estimate& estimate() const { return state_.estimate; }
  /// Drops samples, swarm and estimates; restarts the generator from config.seed.
  void reset();

  [[nodiscard]] const EstimatorConfig& config() const { return state_.config; }
  [[nodiscard]] const std::vector<Sample>& samples() const { return state_.samples; }
  [[nodiscard]] const EstimatorState& state() const { return state_; }
  [[nodiscard]] const Parameterisation& parameterisation() const { return param_; }

 private:
  /// Cold-start seeding on the isotropic grid (PsoOptions::grid_c).
  void seed_from_grid(Swarm& swarm, std::span<const Sample> samples, const CostOptions& cost) const;
  EstimatorState state_;
  Parameterisation param_;
  Rng rng_;
};

/// Offline identification of a recorded batch: validates every sample (kInvalidSample naming
/// the first bad one), adds them all, then calls update() until converged or `max_updates`
/// (at least 2, as the converged rule needs two agreeing updates).
Estimate identify(const std::vector<Sample>& samples, const EstimatorConfig& config, int max_updates = 6);

}  // namespace ftwire::identification
