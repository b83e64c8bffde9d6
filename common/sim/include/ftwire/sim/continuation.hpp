#pragma once
/// @file Quasi-static continuation of the loaded equilibrium along a commanded motion, with snaps.
///
/// ## Method
/// The path is a homotopy s ∈ [0, 1] ↦ (b(s), g(s)); for a motion, b(s) = b0·exp(s·log(b0⁻¹b1))
/// (the SE(3) geodesic) at fixed gravity. The path is cut into substeps of at most `max_rotation`
/// rad and `max_translation`·L m. Each substep: predictor = one Newton step from the previous
/// equilibrium, corrector = damped Newton (equilibrium.hpp). A substep is accepted when Newton
/// converged, the result is stable, and it did not jump: ‖Δâ‖ ≤ `jump_tolerance` or the corrector
/// moved it by at most 30 % of the predicted change (a genuine continuation has a second-order
/// corrector, a jump to another branch an O(1) one). Otherwise the substep is halved, up to
/// `max_halvings` times.
///
/// ## Snap
/// When halving is exhausted the branch has ended (fold: no nearby solution, or the nearby
/// solution lost stability): the wire snaps. At the current b(s) the snap search
/// (find_stable_equilibrium) runs Newton from multiple starts:
///   - the last stable a, and its three symmetric images (rotation by π about the base tangent,
///     reflections in the base x–y and x–z planes: the mirror branches of a buckled wire);
///   - the gravity-free solution reached from the last a (and its images);
///   - a ± e_i in â (12 starts) and `random_starts` draws â ~ N(â_last, 2²) under the seed;
/// keeps the converged stable solutions whose energy (elastic + gravity) is below that of the
/// state being left (a snap releases energy: the wire falls into a lower well) and takes the
/// nearest one to the last stable a in the normalised A metric (the closest such well); if no
/// candidate is lower, the nearest stable one. The result is marked `snapped`
/// and continuation goes on from there. If no stable solution exists the motion stops at the
/// last stable point (ok = false, reason given).
///
/// ## Solver failures are not snaps
/// A substep whose corrector did not converge even at the smallest substep is retried once with
/// the full solver budget from the last equilibrium. If Newton still fails there and J(L) of the
/// last equilibrium is well conditioned (σ_min of the dimensionless Ĵ(L) ≥ 1e-3), there must be a
/// nearby solution the solver missed: the motion stops with ok = false and solver_failed = true
/// (the world reports a solver failure, not a snap). Near a singular J(L) the branch folds (no
/// nearby solution exists): that is a snap with reason "fold". A snap is a physical event, a
/// failed solve the simulator's own.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ftwire/sim/equilibrium.hpp"

namespace ftwire::sim {

struct SnapOptions {
  int random_starts = 12;     ///< random Newton starts around the last a
  double spread = 2.0;        ///< std of the random starts in â (dimensionless)
  int max_evaluations = 120;  ///< forward-integration budget of each start's Newton
};

struct ContinuationOptions {
  double max_rotation = 0.05;      ///< rad per substep
  double max_translation = 0.01;   ///< fraction of L per substep
  int max_halvings = 6;            ///< smallest substep = nominal / 2^max_halvings
  double jump_tolerance = 0.25;    ///< accepted ‖Δâ‖ per substep without further test
  SolveOptions solve{};            ///< tolerance, steps; the corrector's budget is below
  int corrector_iterations = 12;   ///< a corrector needing more means the substep is too long
  int corrector_evaluations = 30;  ///< forward-integration budget per corrector
  SnapOptions snap{};
};

/// One accepted point along the path.
struct PathPoint {
  double s = 0.0;             ///< homotopy parameter in [0, 1]
  Pose b = Pose::Identity();  ///< tip pose, base wire frame
  Vec6 a = Vec6::Zero();      ///< equilibrium base wrench
  bool stable = true;
  bool snapped = false;  ///< reached by a snap from the previous point
  double energy = 0.0;   ///< J
};

struct Snap {
  double s = 0.0;             ///< where on the path
  Pose b = Pose::Identity();  ///< tip pose at the snap
  Vec6 a_before = Vec6::Zero();
  Vec6 a_after = Vec6::Zero();
  std::string reason;  ///< "fold" or "stability lost"
  int candidates = 0;  ///< stable solutions found by the search
};

struct ContinuationResult {
  bool ok = false;             ///< false: stopped early, see error
  bool solver_failed = false;  ///< stopped because the equilibrium solver failed (not physics)
  std::string error;
  double s = 0.0;             ///< parameter reached (1 when ok)
  Vec6 a = Vec6::Zero();      ///< equilibrium at the end
  Pose b = Pose::Identity();  ///< tip pose reached
  bool stable = false;
  double energy = 0.0;
  std::vector<PathPoint> path;  ///< every accepted substep (excluding the start)
  std::vector<Snap> snaps;
};

struct SnapSearch {
  bool found = false;
  Equilibrium best;
  int candidates = 0;  ///< converged stable starts
};

/// Multi-start search for a stable equilibrium at b nearest to a_last (see file doc).
SnapSearch find_stable_equilibrium(const Wire& wire, const Vec3& gravity_base, const Pose& b,
                                   const Vec6& a_last, const ContinuationOptions& opt, std::uint64_t seed);

/// Continues the equilibrium (a0 at b0) to b1 at fixed gravity_base.
ContinuationResult continue_motion(const Wire& wire, const Vec3& gravity_base, const Vec6& a0, const Pose& b0,
                                   const Pose& b1, const ContinuationOptions& opt = {},
                                   std::uint64_t seed = 1);

/// General homotopy: path(s) gives (b, gravity_base) for s ∈ [0, 1]; `span` is a measure of the
/// path length in substep units (number of nominal substeps).
struct Homotopy {
  std::function<Pose(double)> b;
  std::function<Vec3(double)> gravity;
  int nominal_substeps = 1;
};
ContinuationResult continue_homotopy(const Wire& wire, const Homotopy& path, const Vec6& a0,
                                     const ContinuationOptions& opt = {}, std::uint64_t seed = 1);

}  // namespace ftwire::sim
