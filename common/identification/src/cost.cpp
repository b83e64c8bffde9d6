#include "ftwire/identification/cost.hpp"

#include "ftwire/identification/absolute_cost.hpp"
#include "ftwire/identification/differential_cost.hpp"

namespace ftwire::identification {

int residual_count(CostKind kind, int samples) {
  if (samples <= 0) return 0;
  return kind == CostKind::kDifferential ? 6 * (samples - 1) : 6 * samples;
}

rod::ForwardOptions model_options(const CostOptions& opt, bool jacobian) {
  rod::ForwardOptions f;
  f.points = 2;  // only the tip is used
  f.jacobian = jacobian;
  f.stability = false;  // a measured configuration is stable by construction; the test is costly
  f.frames = false;
  f.self_intersection = false;
  f.integrator = rod::Integrator::kLieRk4;
  f.steps = opt.integrator_steps;
  return f;
}

bool residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
               Eigen::VectorXd& r) {
  return opt.kind == CostKind::kDifferential ? differential_residuals(p, samples, opt, r)
                                             : absolute_residuals(p, samples, opt, r);
}

}  // namespace ftwire::identification
