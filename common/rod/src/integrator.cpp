/// The transposed variational right-hand side (integrator.hpp), compiled once.
#include "ftwire/rod/integrator.hpp"

namespace ftwire::rod {

void variational_dot_t(const RodCoefficients& rc, const Vec6& mu, const VarBlock& X, VarBlock& dX) {
  const double k0 = rc.k(0);
  const double k1 = rc.k(1);
  const double k2 = rc.k(2);
  const double t0 = mu(0);
  const double t1 = mu(1);
  const double t2 = mu(2);
  const double f0 = mu(3);
  const double f1 = mu(4);
  const double f2 = mu(5);
  const double u0 = k0 * t0 + rc.u_rest(0);
  const double u1 = k1 * t1 + rc.u_rest(1);
  const double u2 = k2 * t2 + rc.u_rest(2);
  const auto m0 = X.col(0);
  const auto m1 = X.col(1);
  const auto m2 = X.col(2);
  const auto m3 = X.col(3);
  const auto m4 = X.col(4);
  const auto m5 = X.col(5);
  const auto j0 = X.col(6);
  const auto j1 = X.col(7);
  const auto j2 = X.col(8);
  const auto j3 = X.col(9);
  const auto j4 = X.col(10);
  const auto j5 = X.col(11);
  // (τ̂K − û) rows: row0 = (0, −t2 k1 + u2, t1 k2 − u1), row1 = (t2 k0 − u2, 0, −t0 k2 + u0),
  // row2 = (−t1 k0 + u1, t0 k1 − u0, 0).
  dX.col(0) = (u2 - t2 * k1) * m1 + (t1 * k2 - u1) * m2;
  dX.col(1) = (t2 * k0 - u2) * m0 + (u0 - t0 * k2) * m2 + m5;
  dX.col(2) = (u1 - t1 * k0) * m0 + (t0 * k1 - u0) * m1 - m4;
  // f̂K rows and −û f.
  dX.col(3) = (-f2 * k1) * m1 + (f1 * k2) * m2 + u2 * m4 - u1 * m5;
  dX.col(4) = (f2 * k0) * m0 + (-f0 * k2) * m2 + u0 * m5 - u2 * m3;
  dX.col(5) = (-f1 * k0) * m0 + (f0 * k1) * m1 + u1 * m3 - u0 * m4;
  // J rows: K M_τ − û J_ω ; −ê1 J_ω − û J_v.
  dX.col(6) = k0 * m0 + u2 * j1 - u1 * j2;
  dX.col(7) = k1 * m1 + u0 * j2 - u2 * j0;
  dX.col(8) = k2 * m2 + u1 * j0 - u0 * j1;
  dX.col(9) = u2 * j4 - u1 * j5;
  dX.col(10) = u0 * j5 - u2 * j3 + j2;
  dX.col(11) = u1 * j3 - u0 * j4 - j1;
}

}  // namespace ftwire::rod
