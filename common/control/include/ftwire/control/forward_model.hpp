#pragma once
/// @file The controller's forward model: b = Γ_η(a), its Jacobian J_η(a) and stability, either
/// the Kirchhoff rod (rod::forward, DESIGN.md §3), weightless or, for a heavy wire whose line
/// density is known, under its own weight (ForwardOptions::load).
///
/// Why: the measured base wrench ã of a heavy wire includes its weight. The weightless J(ã) then
/// maps a step in A to the wrong gripper twist (for the 3 mm Nitinol wire, 0.82 m, the weight is
/// ≈ 0.4 N against base forces of ~1 N), so each step leaves the straight line in A by more than
/// the step's first-order error, and a path needs many waypoints. With the loaded model, J(ã) is
/// the Jacobian of the wire the sensor actually measures.
#include <optional>
#include <string>

#include "ftwire/control/config.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::control {

/// What the controller's model evaluates at one wire state a (N·m, N; base wire frame).
struct ModelPoint {
  bool ok = false;
  std::string error;             ///< one line when !ok
  Pose tip = Pose::Identity();   ///< Γ(a): second gripper's wire frame in the base wire frame, m
  Mat6 jacobian = Mat6::Zero();  ///< J(a): δb (ω rad, v m, body twist at b) per δa (N·m, N)
  bool singular = false;         ///< a in the model's singular set (rod::is_singular)
  bool stable = false;           ///< no conjugate point on (0, L] (only if asked)
  double conjugate_t = 0.0;      ///< first conjugate point, m (0 if none or not asked)
};

/// rod::forward options of the controller's model for this loading: 2 points, no
/// self-intersection test, the weight ρA·g_base as the load when active.
rod::ForwardOptions model_options(const Loading& load);

/// Γ and, if `jacobian`, J at a; the stability test if `stability` (implies the Jacobian).
/// Weightless when `load` is inactive (ρA = 0 or g = 0), else the rod under its weight
/// ρA·g_base. Never throws: bad input gives ok = false.
ModelPoint evaluate_model(const rod::WireParams& p, const Loading& load, const Vec6& a, bool jacobian,
                          bool stability);

/// The model's equilibrium at gripper pose b (base wire frame) near `seed` (N·m, N): rod::shoot
/// with the same load. Nothing if it does not converge; `error` says why.
std::optional<Vec6> model_equilibrium(const rod::WireParams& p, const Loading& load, const Pose& b,
                                      const Vec6& seed, std::string* error);

}  // namespace ftwire::control
