#pragma once
/// @file Right-hand sides of the Kirchhoff rod ODEs of DESIGN.md §3 (header-only, inlined in
/// the integrators' inner loops; fixed-size Eigen, no allocation).
///
/// Arc length t ∈ [0, L] in m. Body frame: x along the tangent. μ = (τ, f): the wrench
/// (N·m, N) that the distal part exerts on the proximal part, in the body frame at t.
/// Curvature u = K τ + û (1/m), K = diag(1/c1, 1/c2, 1/c3) in 1/(N·m²), û the rest curvature.
///   q' = q · [[û, e1], [0, 0]]   (the body twist of the centreline frame is ξ = (u, e1))
///   τ' = τ × u − e1 × f,   f' = f × u      (componentwise the six equations of DESIGN.md)
///   M' = F(μ) M,  F = ∂μ'/∂μ = [[τ̂K − û, −ê1], [f̂K, −û]]   (M = ∂μ(t)/∂a)
///   J' = G M + H J, G = [[K, 0], [0, 0]], H = −ad(ξ) = [[−û, 0], [−ê1, −û]]
/// J(t) maps δa to the right (body) twist of q(t): q(t; a + δa) ≈ q(t; a) · exp(J(t) δa).
/// μ, M and J do not depend on q, which the integrators exploit.
///
/// ## Distributed load (gravity)
/// A force w per unit length (N/m), constant in the **base wire frame** (weight: w = ρA·g with
/// g expressed in the base frame, load.hpp). Balance of the element [t, t+dt] in the base frame,
/// F = R f the force and m = R τ the torque (about p(t)) of the distal part:
///     F(t+dt) − F(t) + w dt = 0                    ⇒  F' = −w
///     m(t+dt) + (p(t+dt) − p(t)) × F − m(t) = 0    ⇒  m' = −(R e1) × F
/// and with R' = R û, (Rᵀ)' = −û Rᵀ, in body coordinates:
///     f' = f × u − Rᵀ w,     τ' = τ × u − e1 × f     (the weight acts on the centreline)
/// so μ now depends on q through w_b = Rᵀ w. Perturbing R → R exp(δθ̂):
/// δ(Rᵀw) = (I − δθ̂) Rᵀw = [w_b]^ δθ, hence
///     M' = F M − K J,   K = [[0, 0], [[w_b]^, 0]]    (only the force rows, from J's rotation rows)
/// while J' = G M + H J is unchanged. w = 0 gives the equations above exactly. Conserved:
/// R f + w t (the base-frame force plus the weight of [0, t]). Energy of an equilibrium:
/// E = ∫ ½ τ·(K τ) dt − ∫ w·p dt (elastic plus the load's potential, zero at the base point).
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Per-wire constants used by the right-hand sides.
struct RodCoefficients {
  Vec3 k = Vec3::Ones();       ///< compliance 1/c_i, 1/(N·m²)
  Vec3 u_rest = Vec3::Zero();  ///< rest curvature û, 1/m
  Vec3 w = Vec3::Zero();       ///< distributed load per unit length, N/m, base wire frame

  static RodCoefficients from(const WireParams& p, const Vec3& load = Vec3::Zero()) {
    return {p.c.cwiseInverse(), p.u_rest, load};
  }
  [[nodiscard]] bool loaded() const { return w.x() != 0.0 || w.y() != 0.0 || w.z() != 0.0; }
};

/// Elastic energy density ½ τ·(K τ) (J/m).
inline double energy_density(const RodCoefficients& rc, const Vec6& mu) {
  const Vec3 tau = mu.head<3>();
  return 0.5 * tau.dot(rc.k.cwiseProduct(tau));
}

/// Curvature u = K τ + û (1/m) in the body frame.
inline Vec3 curvature(const RodCoefficients& rc, const Vec6& mu) {
  return rc.k.cwiseProduct(mu.head<3>()) + rc.u_rest;
}

/// μ' (N·m/m, N/m).
inline Vec6 mu_dot(const RodCoefficients& rc, const Vec6& mu) {
  const Vec3 tau = mu.head<3>();
  const Vec3 f = mu.tail<3>();
  const Vec3 u = curvature(rc, mu);
  Vec6 d;
  d.head<3>() = tau.cross(u);
  d(1) += f(2);  // −e1 × f = (0, f3, −f2)
  d(2) -= f(1);
  d.tail<3>() = f.cross(u);
  return d;
}

/// Skew matrix of w (local copy so the header stays inline-only).
inline Mat3 skew(const Vec3& w) {
  Mat3 W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

/// Variational right-hand sides: dM = F(μ) M, dJ = G M + H(μ) J.
inline void variational_dot(const RodCoefficients& rc, const Vec6& mu, const Mat6& M, const Mat6& J, Mat6& dM,
                            Mat6& dJ) {
  const Vec3 u = curvature(rc, mu);
  const Mat3 U = skew(u);
  const Mat3 A = skew(mu.head<3>()) * rc.k.asDiagonal() - U;  // ∂τ'/∂τ
  const Mat3 B = skew(mu.tail<3>()) * rc.k.asDiagonal();      // ∂f'/∂τ
  const auto Mt = M.topRows<3>();
  const auto Mf = M.bottomRows<3>();
  const auto Jw = J.topRows<3>();
  const auto Jv = J.bottomRows<3>();
  dM.topRows<3>().noalias() = A * Mt;
  dM.row(1) += Mf.row(2);  // −ê1 M_f
  dM.row(2) -= Mf.row(1);
  dM.bottomRows<3>().noalias() = B * Mt;
  dM.bottomRows<3>().noalias() -= U * Mf;
  dJ.topRows<3>() = rc.k.asDiagonal() * Mt;
  dJ.topRows<3>().noalias() -= U * Jw;
  dJ.bottomRows<3>().noalias() = -U * Jv;
  dJ.row(4) += Jw.row(2);  // −ê1 J_ω
  dJ.row(5) -= Jw.row(1);
}

/// Load terms of the loaded equations given w_b = Rᵀ w (N/m, body frame): μ' −= (0, w_b) and
/// M' −= K J (the force rows get −[w_b]^ J_ω).
inline void add_load(const Vec3& wb, const Mat6& J, Vec6& dmu, Mat6& dM) {
  dmu.tail<3>() -= wb;
  dM.bottomRows<3>().noalias() -= skew(wb) * J.topRows<3>();
}

}  // namespace ftwire::rod
