/// The loaded rod's sixth-order Runge–Kutta–Munthe-Kaas step (integrator.hpp, ode.hpp).
#include <cmath>

#include "ftwire/rod/integrator.hpp"

namespace ftwire::rod {
namespace {

/// θ' for R = R0·exp(θ̂) driven by the body angular rate u (R' = R û): the inverse of the
/// right-trivialised dexp, θ' = dexp⁻¹_{−θ}(u) = u + ½ θ×u + β θ×(θ×u),
/// β = (1 − (θ/2)cot(θ/2))/θ² (series below θ = 0.25 rad, error < 1e-16).
Vec3 dexp_inv_so3(const Vec3& th, const Vec3& u) {
  const double x = th.squaredNorm();
  double beta;
  if (x < 0.0625) {
    beta = 1.0 / 12.0 + x * (1.0 / 720.0 + x * (1.0 / 30240.0 + x * (1.0 / 1209600.0)));
  } else {
    const double t = std::sqrt(x);
    beta = (1.0 - 0.5 * t * std::cos(0.5 * t) / std::sin(0.5 * t)) / x;
  }
  const Vec3 tu = th.cross(u);
  return u + 0.5 * tu + beta * th.cross(tu);
}

/// exp(±θ̂)·v by Rodrigues' formula with the coefficients of so3_series.hpp (no matrix).
Vec3 rotate_by(const Vec3& th, const Vec3& v, double sign) {
  const geometry::So3Coefficients k = geometry::so3_coefficients(th.squaredNorm());
  const Vec3 tv = th.cross(v);
  return v + (sign * k.A) * tv + k.B * th.cross(tv);
}

}  // namespace

void lie_rk6_step_loaded(const RodCoefficients& rc, double h, LieState& s, bool variational) {
  // Butcher's tableau (same as lie_rk6_step_fast), strictly lower part a_ij and weights b_j.
  static constexpr double a[7][6] = {{0, 0, 0, 0, 0, 0},
                                     {1.0 / 3.0, 0, 0, 0, 0, 0},
                                     {0, 2.0 / 3.0, 0, 0, 0, 0},
                                     {1.0 / 12.0, 1.0 / 3.0, -1.0 / 12.0, 0, 0, 0},
                                     {-1.0 / 16.0, 9.0 / 8.0, -3.0 / 16.0, -3.0 / 8.0, 0, 0},
                                     {0, 9.0 / 8.0, -3.0 / 8.0, -3.0 / 4.0, 1.0 / 2.0, 0},
                                     {9.0 / 44.0, -9.0 / 11.0, 63.0 / 44.0, 18.0 / 11.0, 0, -16.0 / 11.0}};
  static constexpr double b[7] = {11.0 / 120.0, 0.0,         27.0 / 40.0, 27.0 / 40.0,
                                  -4.0 / 15.0,  -4.0 / 15.0, 11.0 / 120.0};
  Vec6 kmu[7];
  Vec6 mus[7];  // stage wrenches
  Vec3 wbs[7];  // stage loads in the body frame
  Vec3 kth[7];
  Vec3 kp[7];  // p' in the frame R(t) of the step's start
  double ke[7];
  const Vec3 e1 = Vec3::UnitX();
  const Vec3 wb0 = s.R.transpose() * rc.w;  // load in the body frame at the step's start
  const double wp0 = rc.w.dot(s.p);
  // (μ, θ, p, E) do not depend on M and J: all seven stages first, then the variational block.
  for (int i = 0; i < 7; ++i) {
    Vec6 mu = s.mu;
    Vec3 th = Vec3::Zero();
    Vec3 dp = Vec3::Zero();  // p − p(t) in the start frame
    for (int j = 0; j < i; ++j) {
      const double c = h * a[i][j];
      if (c == 0.0) continue;
      mu.noalias() += c * kmu[j];
      th.noalias() += c * kth[j];
      dp.noalias() += c * kp[j];
    }
    // Stage frame R_i = R(t)·exp(θ̂_i): w_b = exp(−θ̂_i) w_b0, p' = R(t) exp(θ̂_i) e1.
    const Vec3 wb = i == 0 ? wb0 : rotate_by(th, wb0, -1.0);
    const Vec3 u = curvature(rc, mu);
    mus[i] = mu;
    wbs[i] = wb;
    kmu[i] = mu_dot(rc, mu);
    kmu[i].tail<3>() -= wb;
    kth[i] = i == 0 ? u : dexp_inv_so3(th, u);
    kp[i] = i == 0 ? e1 : rotate_by(th, e1, 1.0);
    ke[i] = energy_density(rc, mu) - wp0 - wb0.dot(dp);
  }
  if (variational) {
    // The weightless stage derivatives plus −K J: the force rows of M (columns 3..5 of X) get
    // −[w_b]^ J_ω (columns 6..8).
    const auto dot = [&](int i, const VarBlock& x, VarBlock& d) {
      variational_dot_t(rc, mus[i], x, d);
      const Vec3& wb = wbs[i];
      d.col(3) += wb.z() * x.col(7) - wb.y() * x.col(8);
      d.col(4) += wb.x() * x.col(8) - wb.z() * x.col(6);
      d.col(5) += wb.y() * x.col(6) - wb.x() * x.col(7);
    };
    rk6_variational_step(h, s.X, dot);
  }
  Vec3 th = Vec3::Zero();
  Vec3 dp = Vec3::Zero();
  for (int j = 0; j < 7; ++j) {
    const double c = h * b[j];
    if (c == 0.0) continue;
    s.mu.noalias() += c * kmu[j];
    th.noalias() += c * kth[j];
    dp.noalias() += c * kp[j];
    s.energy += c * ke[j];
  }
  s.p.noalias() += s.R * dp;
  const geometry::So3Coefficients k = geometry::so3_coefficients(th.squaredNorm());
  const Mat3 W = skew(th);
  Mat3 E = Mat3::Identity() + k.A * W;
  E.noalias() += k.B * (W * W);
  s.R = s.R * E;
  s.derivatives = false;
  s.t += h;
}

}  // namespace ftwire::rod
