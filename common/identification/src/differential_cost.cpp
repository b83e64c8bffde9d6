#include "ftwire/identification/differential_cost.hpp"

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/model.hpp"

namespace ftwire::identification {

bool differential_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                            Eigen::VectorXd& r) {
  const int n = static_cast<int>(samples.size());
  r.resize(residual_count(CostKind::kDifferential, n));
  ModelPoint m;
  const double inv_l = 1.0 / opt.length_scale_m;
  for (int i = 0; i + 1 < n; ++i) {
    const Sample& s0 = samples[static_cast<std::size_t>(i)];
    const Sample& s1 = samples[static_cast<std::size_t>(i) + 1];
    const Vec6 da = s1.a - s0.a;  // N·m, N
    const Vec6 a_eval = opt.jacobian_point == JacobianPoint::kMidpoint ? Vec6(0.5 * (s0.a + s1.a)) : s0.a;
    // Gravity at the pair: the first sample's (a fixed base gives the same for both).
    if (!evaluate_model(p, opt, a_eval, true, s0.gravity_base, m)) return false;
    // Predicted body twist of the second gripper (rad, m) minus the measured one.
    Vec6 e = m.jacobian * da - geometry::log_se3(s0.b.inverse() * s1.b);
    e.tail<3>() *= inv_l;
    r.segment<6>(6 * i) = e;
  }
  return true;
}

}  // namespace ftwire::identification
