#include "ftwire/identification/absolute_cost.hpp"

#include "ftwire/geometry/se3.hpp"

namespace ftwire::identification {

bool absolute_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                        Eigen::VectorXd& r) {
  const int n = static_cast<int>(samples.size());
  r.resize(residual_count(CostKind::kAbsolute, n));
  const rod::ForwardOptions fo = model_options(opt, false);
  const double inv_l = 1.0 / opt.length_scale_m;
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples[static_cast<std::size_t>(i)];
    const rod::ForwardResult f = rod::forward(p, s.a, fo);
    if (!f.ok || !f.tip.matrix().allFinite()) return false;
    // Body twist from the predicted to the measured second-gripper pose (rad, m).
    Vec6 e = geometry::log_se3(f.tip.inverse() * s.b);
    e.tail<3>() *= inv_l;
    r.segment<6>(6 * i) = e;
  }
  return true;
}

}  // namespace ftwire::identification
