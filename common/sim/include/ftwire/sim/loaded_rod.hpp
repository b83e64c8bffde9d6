#pragma once
/// @file Forward model of the gravity-loaded Kirchhoff rod: base wrench a → shape, tip pose,
/// tip wrench, loaded Jacobian and stability.
///
/// ## Equations (derivation)
///
/// Conventions of DESIGN.md §3: q(t) = (R, p) is the body frame at arc length t in the base wire
/// frame, μ(t) = (τ, f) the wrench that the distal part (t, L] exerts on the proximal part
/// [0, t], in body coordinates, u = k∘τ + û the curvature (û the rest curvature), w = ρA·g the
/// weight per unit length (N/m) expressed in the **base wire frame** (w = R_world_baseᵀ·ρA·g_world,
/// so the base gripper's world orientation matters).
///
/// World (base-frame) balance of the element [t, t+dt]: the distal part exerts +μ(t+dt) at
/// p(t+dt), the proximal part −μ(t) at p(t), the weight w·dt acts on it. With F = R f and
/// m = R τ (about p(t)):
///     F(t+dt) − F(t) + w dt = 0                      ⇒  F' = −w
///     m(t+dt) + (p(t+dt) − p(t)) × F − m(t) = 0      ⇒  m' = −p' × F = −(R e1) × F
/// Body coordinates, using R' = R û ⇒ (Rᵀ)' = −û Rᵀ:
///     f' = −u × f − Rᵀ w                (gravity-free: f' = −u × f, DESIGN.md's μ4..6')
///     τ' = −u × τ − e1 × f              (unchanged; the weight acts at the centreline)
/// so the world force is no longer conserved: R f decreases by the weight of each element.
/// Free tip, hanging vertically (e1 = w/|w|): f1(t) = ρA g (L − t) > 0, the wire below pulls.
///
/// Variational equations. Perturb a: δμ(0) = δa, q + δq = q·exp(η̂) (right/body twist
/// η = (δθ, δp), rotation first). Then M = ∂μ/∂a and J = ∂η/∂a obey
///     δ(Rᵀ w) = (R δθ̂)ᵀ w = −δθ̂ Rᵀ w = (Rᵀw) × δθ = [Rᵀw]^ δθ
///     δμ' = F(μ) δμ − K η,   K = [[0, 0], [[Rᵀw]^, 0]]   (6×6, blocks 3×3)
///     M'  = F M − K J,        M(0) = I
///     J'  = G M + H J,        J(0) = 0,  G = [[diag(k), 0], [0, 0]],  H = −ad(u, e1) = [[−û, 0], [−ê1, −û]]
/// with F = ∂μ'/∂μ = [[−û + τ̂ diag(k), −ê1], [f̂ diag(k), −û]] (the curvature depends on τ
/// through u = k∘τ + û). The loaded term −K J couples the rotation of the body frame back into
/// the force rows: the weight seen in the body frame turns when the frame turns. w = 0 gives
/// DESIGN.md §3's equations exactly. Tests: J(L) and M(L) against central differences of
/// log(q(L)⁻¹ q(L; a+δa)) and μ(L; a+δa).
///
/// Energy (for choosing among equilibria): E = ∫ ½ Σ τ_i²/c_i dt − ∫ w·p dt (elastic + gravity
/// potential with zero at the base point), J.
///
/// ## Integration
/// Fixed-step classical RK4 on (quaternion, p, μ, M, J, E); the quaternion is renormalised after
/// each step so frames stay orthonormal. Output points fall on integration nodes.
///
/// ## Stability (DESIGN.md §3)
/// Stable iff det J(t) ≠ 0 on (0, L]. The sign test uses the t-scaled dimensionless Jacobian
///     Ĵ(t) = diag(I, I/t) · J(t) · diag(c2/t · I, c2/t² · I)
/// (entries O(1) as t → 0; the scaling is positive so the sign of det is that of det J) and its
/// Hadamard ratio ĥ(t) = det Ĵ / Π_j ‖Ĵ e_j‖ ∈ [−1, 1]. Skip rule: samples with
/// t < max(4h, 0.02·L) are ignored (det J ~ t¹⁴ there; a conjugate point that early needs
/// |f| > (2π/0.02)²·c/L² ≈ 10⁵·c/L², far beyond any load in the simulator), the sign of the first
/// kept sample is the reference. A sign change between two nodes is located by re-integrating that
/// step with 32 sub-steps and interpolating linearly. A sign test cannot see a double root, so
/// every interior local minimum of |ĥ| is examined: if it dips below `marginal_tolerance`·max|ĥ|
/// (a sampled double root ĥ ≈ k(t − t0)² is at most (h/2L)² ≈ 10⁻⁶ of the profile's scale) the
/// equilibrium is reported unstable (`marginal`). The smallest singular value ratio of Ĵ at those
/// minima and at t = L is reported as a cross-check (near the singular set it is small along the
/// whole wire without any dip: that alone is not instability).
#include <string>
#include <vector>

#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

struct RodOptions {
  int steps = 200;                   ///< RK4 steps on [0, L] (rounded up to a multiple of points − 1)
  int points = 0;                    ///< number m of output centreline points, t_k = k·L/(m−1); 0 = none
  bool jacobian = true;              ///< integrate M and J
  bool stability = true;             ///< det J sign test (implies jacobian)
  bool frames = false;               ///< also return R(t_k) at the output points
  double marginal_tolerance = 1e-4;  ///< local min of |ĥ| below this · max|ĥ| = double root
};

struct Stability {
  bool stable = false;        ///< no sign change and no marginal point on (t_skip, L]
  bool marginal = false;      ///< a near-double root was seen (dip of |ĥ|)
  double conjugate_t = 0.0;   ///< first conjugate point (sign change) in m, 0 if none
  double t_skip = 0.0;        ///< samples below this arc length were ignored, m
  double min_singular = 0.0;  ///< smallest σ_min/σ_max of Ĵ seen (local minima and t = L)
  std::vector<double> det_t;  ///< arc lengths of the profile, m
  std::vector<double> det;    ///< Hadamard ratio ĥ(t) of Ĵ(t), dimensionless in [−1, 1]
};

struct RodResult {
  bool ok = false;  ///< false: see error
  std::string error;
  Pose tip = Pose::Identity();  ///< q(L): second gripper's wire frame in the base wire frame
  Vec6 tip_wrench =
      Vec6::Zero();  ///< μ(L), body frame at the tip: wrench the second gripper exerts on the wire, (N·m, N)
  Mat6 jacobian = Mat6::Zero();  ///< J(L): δb (ω, v) ≈ J δa (right/body twist of q(L))
  Mat6 dmu_da = Mat6::Zero();    ///< M(L) = ∂μ(L)/∂a
  std::vector<Vec3> points;      ///< centreline at t_k, base wire frame, m
  std::vector<Mat3> frames;      ///< R(t_k) (if requested)
  double energy = 0.0;           ///< elastic + gravity potential, J
  Stability stability;
};

/// Integrates the loaded rod from the base with μ(0) = a. `gravity_base` is g (m/s²) in the base
/// wire frame (zero = the gravity-free model of common/rod). Never throws: bad input gives
/// ok = false with a one-line error.
RodResult integrate_rod(const Wire& wire, const Vec3& gravity_base, const Vec6& a,
                        const RodOptions& opt = {});

/// The gravity in the base wire frame for a base wire frame pose in the world: R_wbᵀ·g_world.
Vec3 gravity_in_base(const Pose& base_in_world, const Vec3& gravity_world);

}  // namespace ftwire::sim
