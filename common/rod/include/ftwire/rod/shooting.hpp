#pragma once
/// @file The equilibrium solver: find the base wrench a with q(L; a) = b (the boundary value
/// problem of a wire held at both ends) by damped Newton on J(L) with a line search, for the
/// weightless rod or under a distributed load (forward.load, N/m in the base frame).
///
/// Newton runs in the dimensionless wrench â (metric.hpp) on the scaled residual
/// (log(b⁻¹ q(L)) with the translation divided by L), the step capped at a trust radius and
/// backtracked until the residual decreases. When J(L) is singular or the line search fails,
/// Levenberg–Marquardt damping (ÂᵀÂ + λI) is used and raised tenfold per failure, lowered
/// after each accepted step. `max_evaluations` bounds the cost of a failure.
#include <string>

#include "ftwire/rod/forward.hpp"

namespace ftwire::rod {

struct ShootOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;   ///< on ‖log(b⁻¹ q(L))‖ with translation divided by L
  int max_evaluations = 200;  ///< budget of forward integrations
  bool stability = true;      ///< test the solution's stability (ShootResult::stable)
  ForwardOptions forward{};   ///< used for the Newton iterations (points/stability ignored); its
                              ///< `load` is the distributed load of the loaded rod
};

struct ShootResult {
  bool converged = false;
  std::string error;
  Vec6 a = Vec6::Zero();
  double residual = 0.0;  ///< final ‖log(b⁻¹ q(L))‖ (rotation rad, translation/L)
  int iterations = 0;
  bool stable = false;  ///< stability of the solution (if ShootOptions::stability)
  double energy = 0.0;  ///< elastic + load potential of the solution, J (forward.hpp)
  int evaluations = 0;  ///< forward integrations used
};

/// Newton from `seed` (N·m, N; base wire frame). Never throws: bad input or no convergence give
/// converged = false with a one-line error.
ShootResult shoot(const WireParams& p, const Pose& b, const Vec6& seed, const ShootOptions& opt = {});

/// The same branch under a load: a0 is an equilibrium at b of the rod without load; the load
/// opt.forward.load is switched on in substeps (natural-parameter continuation, each substep
/// one shoot() from the previous solution; ⌈γ/0.25⌉ substeps at least, γ = |w|L³/c2, halved up to
/// 6 times when a substep does not converge, loses stability or jumps by more than 1 in â).
/// converged = false (with the reason) if the branch ends: the load would make the wire snap.
ShootResult continue_load(const WireParams& p, const Pose& b, const Vec6& a0, const ShootOptions& opt = {});

}  // namespace ftwire::rod
