#pragma once
/// @file Scale-free stability test: sign of det J on (0, L] (DESIGN.md §3).
///
/// Dimensionless variables: t̃ = t/L, τ̃ = τ L/c2, f̃ = f L²/c2, twists (ω, v/L). The
/// dimensionless Jacobian is Ĵ = S_b J S_a⁻¹ with S_b = diag(1,1,1, 1/L,1/L,1/L) and
/// S_a = diag(L/c2 ·I3, L²/c2 ·I3); det Ĵ = det J · c2⁶/L¹², so its sign is the sign of det J
/// but its size is comparable across wires.
///
/// First-steps rule. det Ĵ(t̃) vanishes like t̃¹⁴ at the base, so its first samples carry only
/// round-off and truncation error of the integrator. The sign test ignores every sample with
/// t̃ < t̃_skip = min(0.05, 0.25 / λ), λ = max(1, |τ̃|, √|f̃|) the dimensionless load scale of
/// the base wrench (|·| the Euclidean norm of the torque / force block). The first conjugate
/// point of any rod lies beyond t̃ ≈ π/λ (Euler: 2π/√f̃, Greenhill: 8.99/τ̃, planar
/// elastica: ≥ π/λ), so nothing is skipped that could hold a root; the reference sign is the
/// sign of the first kept sample, which the integrator resolves (the step count is raised with
/// λ, see default_steps()). Sign changes on the integration grid are refined by regula falsi
/// (Illinois) on a re-integrated partial step to ~1e-13 L. A sign test cannot see a double root,
/// so at every interior local minimum of the Hadamard ratio |det Ĵ| / Π‖Ĵ columns‖ that dips
/// below 1e-3 of its running maximum, and at every interior local minimum of |det Ĵ| itself
/// below 1e-3 of its running maximum (a symmetric column buckling in two planes at once has
/// columns of Ĵ vanishing with det Ĵ, so its Hadamard ratio does not dip; found by the energy
/// Hessian oracle, tests/unit/rod/stability_oracle_test.cpp), σ_min/σ_max of Ĵ(t) is minimised (golden
/// section) over the two grid steps around it; a minimum below kDoubleRootTolerance × its value at the
/// bracket ends is reported as a (double) conjugate point. Near the singular set Ĵ is nearly singular
/// everywhere, which is why both thresholds are relative.
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Relative depth of a σ_min/σ_max dip of Ĵ(t) at which a double root is declared.
inline constexpr double kDoubleRootTolerance = 1e-4;

/// Dimensionless Jacobian Ĵ = S_b J S_a⁻¹.
Mat6 dimensionless_jacobian(const WireParams& p, const Mat6& J);

/// Dimensionless load scale λ = max(1, |τ̃|, √|f̃|) of a base wrench a; with a distributed
/// load w (N/m, base frame) the force along the wire is bounded by |f̃| + γ, γ = |w| L³/c2, so
/// √(|f̃| + γ) enters instead of √|f̃|.
double load_scale(const WireParams& p, const Vec6& a, const Vec3& load = Vec3::Zero());

/// First-steps rule: samples with t̃ < stability_skip(λ) are not used by the sign test.
double stability_skip(double lambda);

/// Default step count of the default (sixth-order, kLieRk6) fixed-step integrator for a wrench
/// a: max(32, ⌈6 λ'⌉), λ' = λ + |û|·L. Error ∝ (λ' h̃)⁶; on strongly bent and twisted shapes
/// ≤ 5e-7·L in position and ≤ 2e-6 rad in rotation, equal to or below the kLieRk4 rule's
/// error (README error table).
int default_steps(const WireParams& p, const Vec6& a, const Vec3& load = Vec3::Zero());

/// Default kLieRk6 step count when only the shape is asked for (no jacobian, no stability, no
/// frames): max(24, ⌈4 λ'⌉); ≤ 5e-6·L in position on the same shapes (4 µm on a 0.82 m wire,
/// far below marker noise and the wire's radius).
int default_steps_shape(const WireParams& p, const Vec6& a, const Vec3& load = Vec3::Zero());

/// Step count of the fourth-order kLieRk4 path (and the output / sign-test grid of the CVODE
/// reference): max(64, ⌈24 λ'⌉), ~1e-7·L on the same shapes.
int default_steps_rk4(const WireParams& p, const Vec6& a, const Vec3& load = Vec3::Zero());

}  // namespace ftwire::rod
