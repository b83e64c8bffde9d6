#include "ftwire/identification/differential_cost.hpp"

#include "ftwire/geometry/se3.hpp"

namespace ftwire::identification {

bool differential_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                            Eigen::VectorXd& r) {
  const int n = static_cast<int>(samples.size());
  r.resize(residual_count(CostKind::kDifferential, n));
  const rod::ForwardOptions fo = model_options(opt, true);
  const double inv_l = 1.0 / opt.length_scale_m;
  for (int i = 0; i + 1 < n; ++i) {
    const Sample& s0 = samples[static_cast<std::size_t>(i)];
    const Sample& s1 = samples[static_cast<std::size_t>(i) + 1];
    const Vec6 da = s1.a - s0.a;  // N·m, N
    const Vec6 a_eval = opt.jacobian_point == JacobianPoint::kMidpoint ? Vec6(0.5 * (s0.a + s1.a)) : s0.a;
    const rod::ForwardResult f = rod::forward(p, a_eval, fo);
    if (!f.ok || !f.jacobian.allFinite()) return false;
    // Predicted body twist of the second gripper (rad, m) minus the measured one.
    Vec6 e = f.jacobian * da - geometry::log_se3(s0.b.inverse() * s1.b);
    e.tail<3>() *= inv_l;
    r.segment<6>(6 * i) = e;
  }
  return true;
}

}  // namespace ftwire::identification
