#include "ftwire/identification/config.hpp"

#include <cmath>

namespace ftwire::identification {

std::optional<std::string> EstimatorConfig::validate() const {
  if (auto e = bounds.validate()) return e;
  if (!(cost.length_scale_m >= 0.0) || !std::isfinite(cost.length_scale_m)) {
    return "cost.length_scale_m must be ≥ 0 (0 = from the L bounds), m";
  }
  if (cost.integrator_steps < 0) return "cost.integrator_steps must be ≥ 0";
  if (auto e = cost.gravity.validate()) return e;
  if (cost.noise.enabled && (!(cost.noise.torque_Nm > 0.0) || !(cost.noise.force_N > 0.0) ||
                             !(cost.noise.rotation_rad > 0.0) || !(cost.noise.translation_m > 0.0)))
    return "cost.noise: every σ must be > 0";
  if (!(cost.noise.huber_delta >= 0.0) || !std::isfinite(cost.noise.huber_delta))
    return "cost.noise.huber_delta must be ≥ 0 (0 = plain least squares)";
  if (pso.particles < 2) return "pso.particles must be ≥ 2";
  if (pso.iterations_per_update < 0) return "pso.iterations_per_update must be ≥ 0";
  if (!(pso.max_velocity > 0.0) || pso.max_velocity > 1.0) return "pso.max_velocity must be in (0, 1]";
  if (pso.stagnation_limit < 1) return "pso.stagnation_limit must be ≥ 1";
  if (pso.initial_iterations < 0) return "pso.initial_iterations must be ≥ 0";
  if (lm.max_iterations < 0) return "lm.max_iterations must be ≥ 0";
  if (lm.starts < 1) return "lm.starts must be ≥ 1";
  if (!(lm.escalation_chi2 >= 0.0)) return "lm.escalation_chi2 must be ≥ 0 (0 disables)";
  if (!(lm.fd_step > 0.0)) return "lm.fd_step must be > 0";
  if (data.min_samples < 2) return "data.min_samples must be ≥ 2";
  if (data.min_distinct_poses < 1) return "data.min_distinct_poses must be ≥ 1";
  if (!(data.min_pose_separation >= 0.0)) return "data.min_pose_separation must be ≥ 0";
  if (!(convergence.max_relative_sigma > 0.0)) return "convergence.max_relative_sigma must be > 0";
  if (!(convergence.max_outlier_fraction >= 0.0 && convergence.max_outlier_fraction <= 1.0))
    return "convergence.max_outlier_fraction must be in [0, 1]";
  if (!(convergence.max_relative_change > 0.0)) return "convergence.max_relative_change must be > 0";
  if (!(convergence.max_condition > 1.0)) return "convergence.max_condition must be > 1";
  if (max_samples != 0 && max_samples < data.min_samples)
    return "max_samples must be 0 or ≥ data.min_samples";
  return std::nullopt;
}

double EstimatorConfig::length_scale() const {
  return cost.length_scale_m > 0.0 ? cost.length_scale_m : std::sqrt(bounds.L_min * bounds.L_max);
}

}  // namespace ftwire::identification
