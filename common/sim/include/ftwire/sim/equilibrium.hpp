#pragma once
/// @file Equilibrium of the simulated wire (with its weight) for a held tip: the boundary value
/// problem q(L; a) = b, solved by the one equilibrium solver of the rod model (rod::shoot,
/// rod/shooting.hpp) with the wire's weight as the distributed load; and the simulator's cold
/// start (multi-start and gravity homotopy through the continuation, continuation.hpp).
#include <cstdint>
#include <string>

#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

struct SolveOptions {
  int max_iterations = 40;
  double tolerance = 1e-10;   ///< on pose_residual (rad-equivalent)
  int steps = 0;              ///< integration steps of each forward model call, 0 = the model's rule
  double max_step = 2.0;      ///< trust region on ‖δâ‖ per Newton step (dimensionless)
  int max_evaluations = 120;  ///< budget of forward integrations (bounds the cost of a failure)
};

struct Equilibrium {
  bool converged = false;
  std::string error;      ///< why it did not converge
  Vec6 a = Vec6::Zero();  ///< base wrench (base wire frame), N·m and N
  double residual = 0.0;  ///< final pose_residual
  int iterations = 0;
  bool stable = false;  ///< the model's stability test (rod/stability.hpp) under the weight
  double energy = 0.0;  ///< elastic + gravity potential, J
};

/// rod::shoot from `seed` for the wire under gravity_base = g in the base wire frame (m/s²).
Equilibrium solve_equilibrium(const Wire& wire, const Vec3& gravity_base, const Pose& b, const Vec6& seed,
                              const SolveOptions& opt = {});

/// Cold start, no seed (documented method):
///  1. gravity-free solution at b: 24 trial wrenches (8 fixed planar/helical arcs and 16 drawn
///     from N(0, 3²) in â under `seed`) are integrated; from the 4 whose tip is nearest to b
///     (pose_residual) the gravity-free equilibrium is continued along the SE(3) geodesic from
///     that tip to b; the stable result of lowest energy wins;
///  2. gravity homotopy at fixed b: g is scaled from 0 to 1 by continuation (with snaps).
///  Fallback when that fails (the gravity-free problem is degenerate when b has a symmetry, e.g.
///  an isotropic wire with both ends on the base x axis: a whole circle of arches solves it and
///  gravity picks one): the same multi-start as 1 but integrated with gravity, and the loaded
///  equilibrium continued along b; lowest energy stable result wins.
/// Returns converged = false with a reason if no stable solution was found.
Equilibrium solve_cold(const Wire& wire, const Vec3& gravity_base, const Pose& b,
                       const SolveOptions& opt = {}, std::uint64_t seed = 1);

/// Gravity-free equilibrium at b (step 1 of solve_cold).
Equilibrium solve_gravity_free(const Wire& wire, const Pose& b, const SolveOptions& opt = {},
                               std::uint64_t seed = 1);

/// Step 2 of solve_cold: continues a solution a0 (valid for gravity_base·λ0) to the full gravity.
Equilibrium add_gravity(const Wire& wire, const Vec3& gravity_base, const Pose& b, const Vec6& a0,
                        const SolveOptions& opt = {}, std::uint64_t seed = 1);

}  // namespace ftwire::sim
