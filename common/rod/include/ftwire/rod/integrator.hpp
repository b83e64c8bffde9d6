#pragma once
/// @file Fixed-step Lie-group integrators of the rod ODEs (header-only: they are the inner loop).
///
/// Sixth-order default (lie_rk6_step_fast, Integrator::kLieRk6): (μ, M, J) by Butcher's
/// seven-stage RK6; q by the sixth-order Magnus step (three Gauss nodes, three commutators) on
/// the curvature of the quintic Hermite interpolant of μ over the step, q(t+h) = q(t)·exp(Ω).
/// One exponential per step, so R stays orthonormal to round-off. ~4× fewer steps than RK4 for
/// the same error (default_steps()), ~2× the work per step. Fourth-order path below:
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
  double energy = 0.0;        ///< ∫₀ᵗ (½ τ·Kτ − w·p) ds, J (ode.hpp)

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
  double energy = 0.0;  ///< ∫₀ᵗ (½ τ·Kτ − w·p) ds, J
  /// μ' and μ'' at t, cached by the sixth-order step for the next step (first same as last);
  /// valid only while `derivatives` is true (cleared by anything that changes μ elsewhere).
  Vec6 dmu = Vec6::Zero();
  Vec6 ddmu = Vec6::Zero();
  bool derivatives = false;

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
    s.energy = r.energy;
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
    r.energy = energy;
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
  const double th2 = w.squaredNorm();
  const geometry::So3Coefficients k = geometry::so3_coefficients(th2);
  // dp = V(w) v with ŵ v and ŵ² v as cross products; exp(ŵ) = I + A ŵ + B (w wᵀ − θ² I).
  const Vec3 wv = w.cross(v);
  const Vec3 dp = v + k.B * wv + k.C * w.cross(wv);
  p.noalias() += R * dp;
  const Vec3 aw = k.A * w;
  const Vec3 bw = k.B * w;
  const double d = 1.0 - k.B * th2;
  Mat3 E;
  E << d + bw.x() * w.x(), bw.x() * w.y() - aw.z(), bw.x() * w.z() + aw.y(),  //
      bw.y() * w.x() + aw.z(), d + bw.y() * w.y(), bw.y() * w.z() - aw.x(),   //
      bw.z() * w.x() - aw.y(), bw.z() * w.y() + aw.x(), d + bw.z() * w.z();
  const Mat3 Rn = R * E;
  R = Rn;
}

/// dX of the transposed variational block (see file comment): rows of M' = F M and
/// J' = G M + H J, F = [[τ̂K − û, −ê1], [f̂K, −û]], G = [[K, 0], [0, 0]], H = [[−û, 0], [−ê1, −û]].
/// Defined once in integrator.cpp (not inline): every caller (the weightless and the loaded
/// steps, in different translation units) then runs the same well-optimised copy.
void variational_dot_t(const RodCoefficients& rc, const Vec6& mu, const VarBlock& X, VarBlock& dX);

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
  s.energy +=
      (h / 6.0) * (energy_density(rc, mu1) + 2.0 * (energy_density(rc, mu2) + energy_density(rc, mu3)) +
                   energy_density(rc, mu4));
  lie_rk4_frame_update(rc, h, mu1, mu2, mu3, mu4, k1 + 2.0 * (k2 + k3) + k4, s.R, s.p, s.mu);
  s.t += h;
}

// ------------------------------------------------------------------ sixth-order path
/// se(3) element (ω, v) (rad, m) for the Magnus increment.
struct Twist {
  Vec3 w;
  Vec3 v;
};

/// Matrix commutator [a, b] in se(3): (ω_a × ω_b, ω_a × v_b − ω_b × v_a).
inline Twist bracket(const Twist& a, const Twist& b) {
  return {a.w.cross(b.w), a.w.cross(b.v) - b.w.cross(a.v)};
}

/// μ'' = ∂μ'/∂μ · μ' (N·m/m², N/m²) given μ and d = μ'.
inline Vec6 mu_ddot(const RodCoefficients& rc, const Vec6& mu, const Vec6& d) {
  const Vec3 u = curvature(rc, mu);
  const Vec3 du = rc.k.cwiseProduct(d.head<3>());
  Vec6 dd;
  dd.head<3>() = d.head<3>().cross(u) + mu.head<3>().cross(du);
  dd(1) += d(5);
  dd(2) -= d(4);
  dd.tail<3>() = d.tail<3>().cross(u) + mu.tail<3>().cross(du);
  return dd;
}

/// Quintic Hermite basis on [0, 1] (values for p0, h p0', h² p0'', p1, h p1', h² p1'') at s.
struct Hermite5Basis {
  double b[6];
};
constexpr Hermite5Basis hermite5_basis(double s) {
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double s4 = s3 * s;
  const double s5 = s4 * s;
  return {{1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5, s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5,
           0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, 10.0 * s3 - 15.0 * s4 + 6.0 * s5,
           -4.0 * s3 + 7.0 * s4 - 3.0 * s5, 0.5 * s3 - s4 + 0.5 * s5}};
}

/// Gauss–Legendre nodes of the sixth-order Magnus step: 1/2 ∓ √15/10 and 1/2.
inline constexpr double kGaussOffset = 0.3872983346207416885;  // √15 / 10

/// Sixth-order Magnus update of the frame over one step of length h (m):
/// q(t+h) = q(t) · exp(Ω) with Ω from the curvatures u_a, u_b, u_c at the three Gauss nodes
/// (Blanes–Casas–Ros 2000, three commutators; written for q' = q ξ, ξ = (u, e1)).
inline void magnus6_frame_update(double h, const Vec3& ua, const Vec3& ub, const Vec3& uc, Mat3& R, Vec3& p) {
  // Blanes et al. write it for Y' = A Y; here Y = q⁻¹, A = −ξ and Ω = −Ω_A. With
  // α1 = hA(½) = (w1, −h e1), α2 = √15 h/3 (A_c − A_a) = (w2, 0), α3 = 10h/3 (A_c − 2A_b + A_a) = (w3, 0):
  //   C1 = [α1, α2], C2 = −[α1, 2α3 + C1]/60, Ω_A = α1 + α3/12 + [−20α1 − α3 + C1, α2 + C2]/240,
  // the brackets written out with the zero and e1 parts (x × e1 = (0, x3, −x2)).
  constexpr double kS15 = 3.8729833462074168852;  // √15
  const auto cross_e1 = [](const Vec3& x) { return Vec3(0.0, x.z(), -x.y()); };
  const Vec3 w1 = -h * ub;
  const Vec3 w2 = (-kS15 * h / 3.0) * (uc - ua);
  const Vec3 w3 = (-10.0 * h / 3.0) * (uc - 2.0 * ub + ua);
  const Twist c1{w1.cross(w2), h * cross_e1(w2)};  // [α1, α2]
  const Vec3 gw = 2.0 * w3 + c1.w;                 // 2α3 + C1 = (gw, c1.v)
  const Twist c2{(-1.0 / 60.0) * w1.cross(gw),     // −[α1, (gw, c1.v)]/60
                 (-1.0 / 60.0) * (w1.cross(c1.v) + h * cross_e1(gw))};
  const Twist l{c1.w - 20.0 * w1 - w3, c1.v + Vec3(20.0 * h, 0.0, 0.0)};
  const Twist r{w2 + c2.w, c2.v};
  const Twist lr = bracket(l, r);
  const Vec3 w = -(w1 + w3 / 12.0 + lr.w / 240.0);
  const Vec3 v = Vec3(h, 0.0, 0.0) - lr.v / 240.0;
  apply_increment(w, v, R, p);
}

/// The variational block's part of one sixth-order step (Butcher's seven-stage tableau, the
/// one shared by the weightless and the loaded step): X += h Σ b_i dX_i with the stage
/// derivatives `dot(i, X_i, dX_i)` (i = 0..6, X_i = X + h Σ_j a_ij dX_j).
template <class Dot>
inline void rk6_variational_step(double h, VarBlock& X, const Dot& dot) {
  VarBlock d1;
  VarBlock d2;
  VarBlock d3;
  VarBlock d4;
  VarBlock d5;
  VarBlock d6;
  VarBlock d7;
  VarBlock xs;
  dot(0, X, d1);
  xs = X + (h / 3.0) * d1;
  dot(1, xs, d2);
  xs = X + (2.0 * h / 3.0) * d2;
  dot(2, xs, d3);
  xs = X + (h / 12.0) * (d1 - d3) + (h / 3.0) * d2;
  dot(3, xs, d4);
  xs = X + (h / 16.0) * (18.0 * d2 - d1 - 3.0 * d3 - 6.0 * d4);
  dot(4, xs, d5);
  xs = X + (h / 8.0) * (9.0 * d2 - 3.0 * d3 - 6.0 * d4 + 4.0 * d5);
  dot(5, xs, d6);
  xs = X + (h / 44.0) * (9.0 * d1 - 36.0 * d2 + 63.0 * d3 + 72.0 * d4 - 64.0 * d6);
  dot(6, xs, d7);
  X += (h / 120.0) * (11.0 * (d1 + d7) + 81.0 * (d3 + d4) - 32.0 * (d5 + d6));
}

/// One step of length h (m) of the sixth-order path: (μ, M, J) by Butcher's seven-stage
/// sixth-order Runge–Kutta method; q by the sixth-order Magnus step on the curvature at the
/// Gauss nodes, taken from the quintic Hermite interpolant of μ (μ, μ', μ'' at both ends, error
/// O(h⁶)). With variational = false X is left untouched.
inline void lie_rk6_step_fast(const RodCoefficients& rc, double h, LieState& s, bool variational) {
  const Vec6 mu0 = s.mu;
  if (!s.derivatives) {
    s.dmu = mu_dot(rc, mu0);
    s.ddmu = mu_ddot(rc, mu0, s.dmu);
  }
  const Vec6 k1 = s.dmu;
  const Vec6 dd0 = s.ddmu;
  const Vec6 m2 = mu0 + (h / 3.0) * k1;
  const Vec6 k2 = mu_dot(rc, m2);
  const Vec6 m3 = mu0 + (2.0 * h / 3.0) * k2;
  const Vec6 k3 = mu_dot(rc, m3);
  const Vec6 m4 = mu0 + h * ((1.0 / 12.0) * k1 + (1.0 / 3.0) * k2 - (1.0 / 12.0) * k3);
  const Vec6 k4 = mu_dot(rc, m4);
  const Vec6 m5 = mu0 + h * ((-1.0 / 16.0) * k1 + (9.0 / 8.0) * k2 - (3.0 / 16.0) * k3 - (3.0 / 8.0) * k4);
  const Vec6 k5 = mu_dot(rc, m5);
  const Vec6 m6 = mu0 + h * ((9.0 / 8.0) * k2 - (3.0 / 8.0) * k3 - (3.0 / 4.0) * k4 + 0.5 * k5);
  const Vec6 k6 = mu_dot(rc, m6);
  const Vec6 m7 = mu0 + h * ((9.0 / 44.0) * k1 - (9.0 / 11.0) * k2 + (63.0 / 44.0) * k3 + (18.0 / 11.0) * k4 -
                             (16.0 / 11.0) * k6);
  const Vec6 k7 = mu_dot(rc, m7);
  const Vec6 mu1 =
      mu0 + h * ((11.0 / 120.0) * (k1 + k7) + (27.0 / 40.0) * (k3 + k4) - (4.0 / 15.0) * (k5 + k6));
  if (variational) {
    const Vec6* stage[7] = {&mu0, &m2, &m3, &m4, &m5, &m6, &m7};
    rk6_variational_step(
        h, s.X, [&](int i, const VarBlock& x, VarBlock& d) { variational_dot_t(rc, *stage[i], x, d); });
  }
  // τ at the Gauss nodes from the quintic Hermite interpolant (only the torque block is needed).
  const Vec6 k_end = mu_dot(rc, mu1);
  const Vec6 dd1 = mu_ddot(rc, mu1, k_end);
  constexpr Hermite5Basis ga = hermite5_basis(0.5 - kGaussOffset);
  constexpr Hermite5Basis gb = hermite5_basis(0.5);
  constexpr Hermite5Basis gc = hermite5_basis(0.5 + kGaussOffset);
  const double hh = h * h;
  const auto tau_at = [&](const Hermite5Basis& g) -> Vec3 {
    return g.b[0] * mu0.head<3>() + (g.b[1] * h) * k1.head<3>() + (g.b[2] * hh) * dd0.head<3>() +
           g.b[3] * mu1.head<3>() + (g.b[4] * h) * k_end.head<3>() + (g.b[5] * hh) * dd1.head<3>();
  };
  const Vec3 ta = tau_at(ga);
  const Vec3 tb = tau_at(gb);
  const Vec3 tc = tau_at(gc);
  const Vec3 ka = rc.k.cwiseProduct(ta);
  const Vec3 kb = rc.k.cwiseProduct(tb);
  const Vec3 kc = rc.k.cwiseProduct(tc);
  // Elastic energy by three-point Gauss–Legendre quadrature on the same nodes (sixth order).
  s.energy += (h / 36.0) * (5.0 * (ta.dot(ka) + tc.dot(kc)) + 8.0 * tb.dot(kb));
  magnus6_frame_update(h, ka + rc.u_rest, kb + rc.u_rest, kc + rc.u_rest, s.R, s.p);
  s.mu = mu1;
  s.dmu = k_end;
  s.ddmu = dd1;
  s.derivatives = true;
  s.t += h;
}

// ------------------------------------------------------------------ loaded sixth-order path
/// One step of length h (m) of the loaded rod (distributed load rc.w ≠ 0, ode.hpp): the same
/// seven-stage sixth-order Butcher tableau as lie_rk6_step_fast, applied to (μ, X, p, E) and, by
/// Runge–Kutta–Munthe-Kaas, to the frame: R = R(t)·exp(θ̂) with θ' = dexp⁻¹_θ(u), θ(t) = 0, so
/// every stage has an exact rotation for its body-frame load w_b = Rᵀ w and R stays orthonormal
/// to round-off. Sixth order for the whole state (convergence test). With w = 0 the (μ, X)
/// stages are those of lie_rk6_step_fast exactly; forward() uses that cheaper step then.
/// Defined in loaded_step.cpp: its own translation unit, so that the weightless inner loop's
/// inlining in forward.cpp is not crowded out.
void lie_rk6_step_loaded(const RodCoefficients& rc, double h, LieState& s, bool variational);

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
  s.energy +=
      (h / 6.0) * (energy_density(rc, mu1) + 2.0 * (energy_density(rc, mu2) + energy_density(rc, mu3)) +
                   energy_density(rc, mu4));
  lie_rk4_frame_update(rc, h, mu1, mu2, mu3, mu4, k1 + 2.0 * (k2 + k3) + k4, s.R, s.p, s.mu);
  s.t += h;
}

}  // namespace ftwire::rod
