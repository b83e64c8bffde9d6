#pragma once
/// @file Fixed-step Lie-group RK4 integrator of the rod ODEs (header-only: it is the inner loop).
///
/// (μ, M, J) live in a vector space and do not depend on q, so they take a classical RK4 step.
/// The frame q ∈ SE(3) is advanced by one exponential of the fourth-order Magnus-type
/// increment built from the RK4 stage curvatures u1..u4 (stages at t, t+h/2, t+h/2, t+h):
///   Ω = h/6 (ξ1 + 2ξ2 + 2ξ3 + ξ4) + h²/12 [ξ1, ξ4],   ξ_i = (u_i, e1),
///   q(t+h) = q(t) · exp(Ω).
/// The step is fourth order in h for the whole state (checked by the convergence test), and R
/// stays orthonormal to round-off because it only ever gets multiplied by exact rotations.
///
/// Fast path (LieState, lie_rk4_step_fast): the variational matrices are stored transposed,
/// X = [M; J]ᵀ (6×12, column r = row r of [M; J]), so that the right-hand side
/// dX = ([F 0; G H] [M; J])ᵀ is a handful of scaled sums of contiguous 6-vectors (rows of M, J)
/// with scalar coefficients from the 3×3 blocks of F and H — no dense 6×6 products, and it
/// vectorises. The result is identical in exact arithmetic to the RodState path.
#include "ftwire/geometry/so3_series.hpp"
#include "ftwire/rod/ode.hpp"

namespace ftwire::rod {

/// Full state of the rod at arc length t.
struct RodState {
  double t = 0.0;             ///< arc length, m
  Mat3 R = Mat3::Identity();  ///< rotation of the body frame at t in the base frame
  Vec3 p = Vec3::Zero();      ///< centreline point at t in the base frame, m
  Vec6 mu = Vec6::Zero();     ///< μ(t) body-frame wrench (N·m, N)
  Mat6 M = Mat6::Identity();  ///< ∂μ(t)/∂a
  Mat6 J = Mat6::Zero();      ///< J(t): body twist of q(t) per δa (rad, m per N·m or N)

  /// Initial state q = I, μ = a, M = I, J = 0.
  static RodState initial(const Vec6& a) {
    RodState s;
    s.mu = a;
    return s;
  }
  /// q(t) as a Pose.
  Pose pose() const {
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = p;
    return T;
  }
};

/// Transposed variational block X = [M; J]ᵀ.
using VarBlock = Eigen::Matrix<double, 6, 12>;

/// State of the fast fixed-step path (same content as RodState, M and J stored as X).
struct LieState {
  double t = 0.0;
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  Vec6 mu = Vec6::Zero();
  VarBlock X = initial_block();

  static VarBlock initial_block() {
    VarBlock X;
    X.leftCols<6>().setIdentity();
    X.rightCols<6>().setZero();
    return X;
  }
  static LieState initial(const Vec6& a) {
    LieState s;
    s.mu = a;
    return s;
  }
  static LieState from(const RodState& r) {
    LieState s;
    s.t = r.t;
    s.R = r.R;
    s.p = r.p;
    s.mu = r.mu;
    s.X.leftCols<6>() = r.M.transpose();
    s.X.rightCols<6>() = r.J.transpose();
    return s;
  }
  [[nodiscard]] Mat6 M() const { return X.leftCols<6>().transpose(); }
  [[nodiscard]] Mat6 J() const { return X.rightCols<6>().transpose(); }
  [[nodiscard]] RodState to_rod_state() const {
    RodState r;
    r.t = t;
    r.R = R;
    r.p = p;
    r.mu = mu;
    r.M = M();
    r.J = J();
    return r;
  }
  Pose pose() const {
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = p;
    return T;
  }
};

/// Applies q ← q · exp(Ω) with Ω = (w, v) (rad, m).
inline void apply_increment(const Vec3& w, const Vec3& v, Mat3& R, Vec3& p) {
  const geometry::So3Coefficients k = geometry::so3_coefficients(w.squaredNorm());
  // dp = V(w) v with ŵ v and ŵ² v as cross products; R·exp(ŵ) = R + A (Rŵ) + B (Rŵ) ŵ.
  const Vec3 wv = w.cross(v);
  const Vec3 dp = v + k.B * wv + k.C * w.cross(wv);
  p.noalias() += R * dp;
  const Mat3 RW = R * skew(w);
  const Mat3 RW2 = RW * skew(w);
  R += k.A * RW + k.B * RW2;
}

/// dX of the transposed variational block (see file comment): rows of M' = F M and
/// J' = G M + H J, F = [[τ̂K − û, −ê1], [f̂K, −û]], G = [[K, 0], [0, 0]], H = [[−û, 0], [−ê1, −û]].
inline void variational_dot_t(const RodCoefficients& rc, const Vec6& mu, const VarBlock& X, VarBlock& dX) {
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

/// The (μ, q) part of one step, given the four RK4 stage wrenches; advances q and μ.
inline void lie_rk4_frame_update(const RodCoefficients& rc, double h, const Vec6& mu1, const Vec6& mu2,
                                 const Vec6& mu3, const Vec6& mu4, const Vec6& kmu, Mat3& R, Vec3& p,
                                 Vec6& mu) {
  const Vec3 u1 = curvature(rc, mu1);
  const Vec3 u2 = curvature(rc, mu2);
  const Vec3 u3 = curvature(rc, mu3);
  const Vec3 u4 = curvature(rc, mu4);
  const double c = h * h / 12.0;
  const Vec3 w = (h / 6.0) * (u1 + 2.0 * (u2 + u3) + u4) + c * u1.cross(u4);
  // [ξ1, ξ4] translation part: u1 × e1 + e1 × u4 = e1 × (u4 − u1).
  const Vec3 du = u4 - u1;
  const Vec3 v(h, -c * du(2), c * du(1));
  apply_increment(w, v, R, p);
  mu += (h / 6.0) * kmu;
}

/// One step of length h (m) of the fast path. With variational = false X is left untouched.
inline void lie_rk4_step_fast(const RodCoefficients& rc, double h, LieState& s, bool variational) {
  const double h2 = 0.5 * h;
  const Vec6 mu1 = s.mu;
  const Vec6 k1 = mu_dot(rc, mu1);
  const Vec6 mu2 = mu1 + h2 * k1;
  const Vec6 k2 = mu_dot(rc, mu2);
  const Vec6 mu3 = mu1 + h2 * k2;
  const Vec6 k3 = mu_dot(rc, mu3);
  const Vec6 mu4 = mu1 + h * k3;
  const Vec6 k4 = mu_dot(rc, mu4);
  if (variational) {
    VarBlock d;
    VarBlock acc;
    VarBlock Xs;
    variational_dot_t(rc, mu1, s.X, d);
    acc = d;
    Xs = s.X + h2 * d;
    variational_dot_t(rc, mu2, Xs, d);
    acc += 2.0 * d;
    Xs = s.X + h2 * d;
    variational_dot_t(rc, mu3, Xs, d);
    acc += 2.0 * d;
    Xs = s.X + h * d;
    variational_dot_t(rc, mu4, Xs, d);
    acc += d;
    s.X += (h / 6.0) * acc;
  }
  lie_rk4_frame_update(rc, h, mu1, mu2, mu3, mu4, k1 + 2.0 * (k2 + k3) + k4, s.R, s.p, s.mu);
  s.t += h;
}

/// One step of length h (m). With variational = false M and J are left untouched.
inline void lie_rk4_step(const RodCoefficients& rc, double h, RodState& s, bool variational) {
  if (variational) {
    LieState f = LieState::from(s);
    lie_rk4_step_fast(rc, h, f, true);
    s = f.to_rod_state();
    return;
  }
  const double h2 = 0.5 * h;
  const Vec6 mu1 = s.mu;
  const Vec6 k1 = mu_dot(rc, mu1);
  const Vec6 mu2 = mu1 + h2 * k1;
  const Vec6 k2 = mu_dot(rc, mu2);
  const Vec6 mu3 = mu1 + h2 * k2;
  const Vec6 k3 = mu_dot(rc, mu3);
  const Vec6 mu4 = mu1 + h * k3;
  const Vec6 k4 = mu_dot(rc, mu4);
  lie_rk4_frame_update(rc, h, mu1, mu2, mu3, mu4, k1 + 2.0 * (k2 + k3) + k4, s.R, s.p, s.mu);
  s.t += h;
}

}  // namespace ftwire::rod
