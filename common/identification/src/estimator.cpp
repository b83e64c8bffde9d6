#include "ftwire/identification/estimator.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "ftwire/identification/cost.hpp"
#include "ftwire/identification/data_check.hpp"
#include "ftwire/identification/levenberg_marquardt.hpp"
#include "ftwire/identification/uncertainty.hpp"

namespace ftwire::identification {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

const EstimatorConfig& checked(const EstimatorConfig& c) {
  if (auto e = c.validate()) throw std::invalid_argument("identification config: " + *e);
  return c;
}

/// Applies the documented converged rule (ConvergenceOptions) to a kOk estimate.
bool converged_rule(const Estimate& e, const Estimate& prev, const Parameterisation& param,
                    const ConvergenceOptions& opt, bool whitened) {
  if (!e.ok() || !e.lm_converged) return false;
  if (whitened && !(e.outliers <= opt.max_outlier_fraction * e.samples)) return false;
  const Eigen::Vector4d eta(e.c[0], e.c[1], e.c[2], e.L);
  const Eigen::Vector4d sig(e.sigma_c[0], e.sigma_c[1], e.sigma_c[2], e.sigma_L);
  for (int j = 0; j < 4; ++j) {
    if (!(sig[j] <= opt.max_relative_sigma * eta[j])) return false;
  }
  const Eigen::VectorXd th = param.theta(eta);
  const Eigen::VectorXd range = param.upper() - param.lower();
  for (int k = 0; k < th.size(); ++k) {
    if (th[k] - param.lower()[k] < opt.bound_margin * range[k]) return false;
    if (param.upper()[k] - th[k] < opt.bound_margin * range[k]) return false;
  }
  if (!prev.ok()) return false;
  const Eigen::Vector4d eta_prev(prev.c[0], prev.c[1], prev.c[2], prev.L);
  for (int j = 0; j < 4; ++j) {
    if (!(std::abs(eta[j] - eta_prev[j]) <= opt.max_relative_change * eta[j])) return false;
  }
  return true;
}

}  // namespace

void Estimator::seed_from_grid(Swarm& swarm, std::span<const Sample> samples, const CostOptions& cost) const {
  const PsoOptions& po = state_.config.pso;
  if (po.grid_c <= 0 || po.grid_L <= 0) return;
  const std::span<const Sample> few = samples.first(std::min<std::size_t>(samples.size(), 10));
  const Bounds& b = state_.config.bounds;
  const double c_lo = std::log(b.c_min.maxCoeff()), c_hi = std::log(b.c_max.minCoeff());
  const double L_lo = std::log(b.L_min), L_hi = std::log(b.L_max);
  struct Point {
    double cost;
    Eigen::VectorXd u;
  };
  std::vector<Point> pts;
  Eigen::VectorXd r;
  for (int i = 0; i < po.grid_c; ++i) {
    const double lc = c_lo + (c_hi - c_lo) * (i + 0.5) / po.grid_c;
    for (int k = 0; k < po.grid_L; ++k) {
      const double lL = L_lo + (L_hi - L_lo) * (k + 0.5) / po.grid_L;
      const Eigen::Vector4d eta(std::exp(lc), std::exp(lc), std::exp(lc), std::exp(lL));
      const Eigen::VectorXd u = param_.to_unit(param_.clamp(param_.theta(eta)));
      if (!residuals(param_.params(param_.from_unit(u)), few, cost, r)) continue;
      const double v = r.squaredNorm();
      if (std::isfinite(v)) pts.push_back({v, u});
    }
  }
  std::stable_sort(pts.begin(), pts.end(), [](const Point& x, const Point& y) { return x.cost < y.cost; });
  // Best half of the swarm onto the best grid points that are not grid neighbours of each other.
  const double min_sep = 1.5 / std::min(po.grid_c, po.grid_L);
  std::vector<Eigen::VectorXd> chosen;
  const std::size_t want = swarm.particles().size() / 2;
  for (const Point& p : pts) {
    if (chosen.size() >= want) break;
    bool distinct = true;
    for (const auto& q : chosen) distinct = distinct && (p.u - q).lpNorm<Eigen::Infinity>() >= min_sep;
    if (distinct) chosen.push_back(p.u);
  }
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    Particle& p = swarm.particles()[swarm.particles().size() - 1 - i];  // keep particle 0 (centre)
    p.x = chosen[i];
    p.best_x = chosen[i];
  }
}

Estimator::Estimator(const EstimatorConfig& config)
    : param_(checked(config).bounds, config.round), rng_(config.seed) {
  state_.config = config;
  state_.rng = rng_.state();
}

Estimator::Estimator(EstimatorState state)
    : state_(std::move(state)), param_(checked(state_.config).bounds, state_.config.round) {
  const int d = param_.dimension();
  for (const Particle& p : state_.particles) {
    if (p.x.size() != d || p.v.size() != d || p.best_x.size() != d) {
      throw std::invalid_argument("identification state: particle dimension does not match the config");
    }
  }
  for (const Sample& s : state_.samples) {
    if (auto e = validate(s)) throw std::invalid_argument("identification state: stored sample: " + *e);
  }
  rng_.set_state(state_.rng);
}

std::optional<std::string> Estimator::add_sample(const Sample& s) {
  if (auto e = validate(s)) return e;
  state_.samples.push_back(s);
  const int cap = state_.config.max_samples;
  if (cap > 0 && static_cast<int>(state_.samples.size()) > cap) {
    state_.samples.erase(state_.samples.begin(),
                         state_.samples.begin() + (static_cast<long>(state_.samples.size()) - cap));
  }
  return std::nullopt;
}

void Estimator::reset() {
  state_.samples.clear();
  state_.particles.clear();
  state_.estimate = Estimate{};
  state_.previous = Estimate{};
  state_.updates = 0;
  rng_ = Rng(state_.config.seed);
  state_.rng = rng_.state();
}

const Estimate& Estimator::update() {
  const auto t0 = std::chrono::steady_clock::now();
  const EstimatorConfig& cfg = state_.config;
  state_.previous = state_.estimate;
  ++state_.updates;
  Estimate e;
  e.update = state_.updates;
  e.samples = static_cast<int>(state_.samples.size());
  auto finish = [&]() -> const Estimate& {
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state_.estimate = e;
    state_.rng = rng_.state();
    return state_.estimate;
  };

  CostOptions cost = cfg.cost;
  cost.length_scale_m = cfg.length_scale();
  const std::span<const Sample> samples(state_.samples);
  const DataCheck dc = check_samples(samples, cfg.data, cost.length_scale_m);
  e.distinct_poses = dc.distinct_poses;
  if (dc.status != Status::kOk) {
    e.status = dc.status;
    e.message = dc.message;
    return finish();
  }

  const ResidualFunction residual_fn = [&](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
    return residuals(param_.params(theta), samples, cost, r);
  };
  Eigen::VectorXd r;
  const UnitObjective objective = [&](const Eigen::VectorXd& u) {
    if (!residuals(param_.params(param_.from_unit(u)), samples, cost, r)) return kInf;
    const double c = r.squaredNorm();
    return std::isfinite(c) ? c : kInf;
  };

  // Global stage.
  Swarm swarm;
  const bool fresh = state_.particles.empty();
  if (fresh) {
    const Eigen::VectorXd centre = Eigen::VectorXd::Constant(param_.dimension(), 0.5);
    swarm = Swarm(param_.dimension(), cfg.pso, rng_, &centre);
    seed_from_grid(swarm, samples, cost);
  } else {
    swarm.set_options(cfg.pso);
    swarm.particles() = std::move(state_.particles);
  }
  swarm.refresh(objective);
  const int iterations = fresh ? std::max(cfg.pso.initial_iterations, cfg.pso.iterations_per_update)
                               : cfg.pso.iterations_per_update;
  for (int it = 0; it < iterations; ++it) e.reseeded += swarm.step(objective, rng_);
  state_.particles = swarm.particles();  // keep the swarm even if the local stage fails
  if (!std::isfinite(swarm.best_cost())) {
    e.status = Status::kModelFailure;
    e.message = "the rod model failed for every particle (check bounds and samples)";
    return finish();
  }

  // Local stage: LM from the best few distinct personal bests (the global best holds the
  // previous optimum if it is still the best); the lowest final cost wins.
  std::vector<int> order(swarm.particles().size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) {
    return swarm.particles()[static_cast<std::size_t>(i)].best_cost <
           swarm.particles()[static_cast<std::size_t>(j)].best_cost;
  });
  std::vector<Eigen::VectorXd> starts;
  LmResult lm;
  auto refine_from = [&](int wanted) {
    for (int i : order) {
      const Particle& p = swarm.particles()[static_cast<std::size_t>(i)];
      if (static_cast<int>(starts.size()) >= wanted || !std::isfinite(p.best_cost)) break;
      bool distinct = true;
      for (const auto& u0 : starts) distinct = distinct && (p.best_x - u0).lpNorm<Eigen::Infinity>() >= 0.05;
      if (!distinct) continue;
      starts.push_back(p.best_x);
      LmResult trial = levenberg_marquardt(residual_fn, param_.from_unit(p.best_x), param_.lower(),
                                           param_.upper(), cfg.lm);
      if (trial.ok && (!lm.ok || trial.cost < lm.cost)) lm = std::move(trial);
    }
  };
  refine_from(std::max(cfg.lm.starts, 1));
  // Escalation: with whitened residuals the cost of a fit is ≈ its residual count; one far above
  // it means every start sat in a wrong basin, so LM is tried from every distinct personal best.
  if (cost.noise.enabled && cfg.lm.escalation_chi2 > 0.0 && lm.ok &&
      lm.cost > cfg.lm.escalation_chi2 * static_cast<double>(lm.r.size())) {
    refine_from(static_cast<int>(swarm.particles().size()));
  }
  if (!lm.ok) {
    e.status = Status::kModelFailure;
    e.message = "local refinement: " + lm.reason;
    return finish();
  }
  swarm.offer(param_.to_unit(lm.theta), lm.cost);
  state_.particles = swarm.particles();

  const Eigen::Vector4d eta = param_.eta(lm.theta);
  e.c = eta.head<3>();
  e.L = eta[3];
  e.cost = lm.cost;
  e.rms = lm.r.size() > 0 ? std::sqrt(lm.cost / static_cast<double>(lm.r.size())) : 0.0;
  e.lm_converged = lm.converged;
  e.outliers = 0;
  if (cost.noise.enabled && cost.kind == CostKind::kAbsolute) {
    // Huber-scaled blocks keep ‖r_i‖ > δ exactly when the unscaled norm exceeds δ.
    const double delta = cost.noise.huber_delta > 0.0 ? cost.noise.huber_delta : 5.0;
    for (Eigen::Index i = 0; i + 6 <= lm.r.size(); i += 6)
      e.outliers += lm.r.segment<6>(i).norm() > delta ? 1 : 0;
  }
  e.lm_iterations = lm.iterations;

  const Uncertainty u = gauss_newton_uncertainty(lm.jacobian, lm.r, param_, lm.theta);
  e.condition = u.condition;
  if (!u.ok || !(u.condition <= cfg.convergence.max_condition)) {
    std::ostringstream os;
    os << "the data do not determine every parameter (curvature condition number " << u.condition << " > "
       << cfg.convergence.max_condition << "): excite torsion and bending";
    e.status = Status::kUnobservable;
    e.message = os.str();
    return finish();
  }
  e.sigma_c = u.sigma.head<3>();
  e.sigma_L = u.sigma[3];
  e.status = Status::kOk;
  e.converged = converged_rule(e, state_.previous, param_, cfg.convergence, cfg.cost.noise.enabled);
  return finish();
}

Estimate identify(const std::vector<Sample>& samples, const EstimatorConfig& config, int max_updates) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (auto why = validate(samples[i])) {
      Estimate e;
      e.status = Status::kInvalidSample;
      e.message = "sample " + std::to_string(i) + ": " + *why;
      e.samples = static_cast<int>(samples.size());
      return e;
    }
  }
  Estimator est(config);
  for (const Sample& s : samples) est.add_sample(s);
  double seconds = 0.0;
  Estimate e;
  for (int k = 0; k < std::max(max_updates, 2); ++k) {
    e = est.update();
    seconds += e.seconds;
    if (e.converged) break;
    if (e.status == Status::kTooFewSamples || e.status == Status::kSinglePose ||
        e.status == Status::kInvalidSample) {
      break;
    }
  }
  e.seconds = seconds;
  return e;
}

}  // namespace ftwire::identification
