#include "ftwire/rod/stability.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/rod/metric.hpp"

namespace ftwire::rod {

Mat6 dimensionless_jacobian(const WireParams& p, const Mat6& J) {
  Mat6 Jh = J;
  const double L = p.L;
  const double c2 = p.c(1);
  Jh.bottomRows<3>() /= L;
  Jh.leftCols<3>() *= c2 / L;
  Jh.rightCols<3>() *= c2 / (L * L);
  return Jh;
}

double load_scale(const WireParams& p, const Vec6& a, const Vec3& load) {
  const Vec6 ah = normalise(p, a);
  const double gamma = load.norm() * p.L * p.L * p.L / p.c(1);
  return std::max({1.0, ah.head<3>().norm(), std::sqrt(ah.tail<3>().norm() + gamma)});
}

double stability_skip(double lambda) { return std::min(0.05, 0.25 / std::max(1.0, lambda)); }

int default_steps(const WireParams& p, const Vec6& a, const Vec3& load) {
  // Error of the 6th-order step ~ (λ h̃)⁶: 6 steps per unit of λ match or beat the 4th-order
  // rule below on the strongly bent and twisted shapes of the error table (README), 32 at least.
  const double lambda = load_scale(p, a, load) + (p.u_rest * p.L).norm();
  const double n = std::ceil(6.0 * lambda);
  return static_cast<int>(std::clamp(n, 32.0, 5000.0));
}

int default_steps_shape(const WireParams& p, const Vec6& a, const Vec3& load) {
  // Shape only (no J, no stability): positions need less than J(L) and the det J sign test, so
  // 4 steps per unit of λ (24 at least); error ∝ (λ' h̃)⁶ is ≈ 10–20× the J rule's, ≤ 5e-6·L.
  const double lambda = load_scale(p, a, load) + (p.u_rest * p.L).norm();
  const double n = std::ceil(4.0 * lambda);
  return static_cast<int>(std::clamp(n, 24.0, 5000.0));
}

int default_steps_rk4(const WireParams& p, const Vec6& a, const Vec3& load) {
  // Error of the 4th-order step ~ (λ h̃)⁴: 24 steps per unit of λ keep it near 1e-7 L on the
  // strongly bent and twisted shapes of the error table (README), 64 at least.
  const double lambda = load_scale(p, a, load) + (p.u_rest * p.L).norm();
  const double n = std::ceil(24.0 * lambda);
  return static_cast<int>(std::clamp(n, 64.0, 20000.0));
}

}  // namespace ftwire::rod
