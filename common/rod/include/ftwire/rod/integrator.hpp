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

/// Applies q ← q · exp(Ω) with Ω = (w, v) (rad, m).
inline void apply_increment(const Vec3& w, const Vec3& v, Mat3& R, Vec3& p) {
  const geometry::So3Coefficients k = geometry::so3_coefficients(w.squaredNorm());
  const Mat3 W = skew(w);
  const Mat3 W2 = W * W;
  const Vec3 dp = v + k.B * (W * v) + k.C * (W2 * v);
  p.noalias() += R * dp;
  const Mat3 dR = Mat3::Identity() + k.A * W + k.B * W2;
  R = (R * dR).eval();
}

/// One step of length h (m). With variational = false M and J are left untouched.
inline void lie_rk4_step(const RodCoefficients& rc, double h, RodState& s, bool variational) {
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
    Mat6 dM1, dJ1, dM2, dJ2, dM3, dJ3, dM4, dJ4;
    variational_dot(rc, mu1, s.M, s.J, dM1, dJ1);
    Mat6 Ms = s.M + h2 * dM1;
    Mat6 Js = s.J + h2 * dJ1;
    variational_dot(rc, mu2, Ms, Js, dM2, dJ2);
    Ms = s.M + h2 * dM2;
    Js = s.J + h2 * dJ2;
    variational_dot(rc, mu3, Ms, Js, dM3, dJ3);
    Ms = s.M + h * dM3;
    Js = s.J + h * dJ3;
    variational_dot(rc, mu4, Ms, Js, dM4, dJ4);
    s.M += (h / 6.0) * (dM1 + 2.0 * (dM2 + dM3) + dM4);
    s.J += (h / 6.0) * (dJ1 + 2.0 * (dJ2 + dJ3) + dJ4);
  }
  const Vec3 u1 = curvature(rc, mu1);
  const Vec3 u2 = curvature(rc, mu2);
  const Vec3 u3 = curvature(rc, mu3);
  const Vec3 u4 = curvature(rc, mu4);
  const double c = h * h / 12.0;
  const Vec3 w = (h / 6.0) * (u1 + 2.0 * (u2 + u3) + u4) + c * u1.cross(u4);
  // [ξ1, ξ4] translation part: u1 × e1 + e1 × u4 = e1 × (u4 − u1).
  const Vec3 du = u4 - u1;
  const Vec3 v(h, -c * du(2), c * du(1));
  apply_increment(w, v, s.R, s.p);
  s.mu += (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4);
  s.t += h;
}

}  // namespace ftwire::rod
