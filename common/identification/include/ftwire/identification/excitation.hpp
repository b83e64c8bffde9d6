#pragma once
/// @file Excitation planning for online identification: a short, seeded, random sequence of
/// second-gripper poses b around the current one, each predicted (with nominal parameters) to
/// keep the wire in a stable, non-singular configuration, inside workspace limits.
///
/// Why: identification needs samples at several distinct, informative poses (issue 6); a
/// random walk of small steps excites all four parameters while staying close to the current,
/// known-stable configuration. The prediction uses the nominal parameters, which are only
/// approximately right, so steps are kept small and every pose is also checked half-way.
///
/// Prediction of the wire state for a target pose b' = b·exp(δb) (right, body twist (ω, v),
/// DESIGN.md §3): a' ≈ a + J(a)⁻¹δb, then `newton_iterations` corrections
/// a' ← a' + J(a')⁻¹ log(Γ(a')⁻¹ b') on the forward model Γ with nominal parameters; the pose
/// is accepted only if rod::forward(a').stable, a' is not singular, the model tip reproduces b'
/// (so the predicted configuration is really the one the gripper is sent to), and the half-way
/// state (a + a')/2 is stable too.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::identification {

/// Limits and sizes of an excitation; lengths in m, angles in rad, all in the base wire frame.
struct ExcitationOptions {
  int poses = 8;                     ///< number of target poses
  double step_translation_m = 0.02;  ///< max translation of one step (uniform in a ball)
  double step_rotation_rad = 0.12;   ///< max rotation angle of one step (uniform in a ball)
  /// Workspace limits relative to the start pose b0: the position of every target stays within
  /// this distance of b0's position and its orientation within this angle of b0's.
  double max_translation_m = 0.06;
  double max_rotation_rad = 0.35;
  /// Optional absolute box on the target position in the base wire frame (m); ignored when
  /// box_min(i) ≥ box_max(i) on an axis (default: no box).
  geometry::Vec3 box_min = geometry::Vec3::Zero();
  geometry::Vec3 box_max = geometry::Vec3::Zero();
  /// Minimum distance of a target position from the base point (m): keeps the gripper clear
  /// of the base gripper.
  double min_base_distance_m = 0.05;
  /// Largest step of the predicted wire state in the normalised metric (rod/metric.hpp): keeps
  /// the linear prediction meaningful.
  double max_state_step = 1.5;
  int newton_iterations = 3;
  /// Accept a prediction only if Γ(a') is within this of b' (rad, and m relative to L).
  double max_prediction_error = 1e-3;
  int attempts_per_pose = 60;  ///< random draws per pose before giving up
  std::uint64_t seed = 1;

  /// Error message for the first invalid field, nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

struct ExcitationPose {
  geometry::Pose b = geometry::Pose::Identity();  ///< target of the second gripper's wire frame
  geometry::Vec6 a = geometry::Vec6::Zero();      ///< predicted wire state there (N·m, N)
};

struct ExcitationPlan {
  bool ok = false;
  std::string error;                  ///< one line when !ok
  std::vector<ExcitationPose> poses;  ///< in execution order (starting from b0, not including it)
};

/// Plans `opt.poses` target poses starting at the current (a0, b0) with nominal parameters.
/// b0 is the measured pose; when the nominal model's Γ(a0) differs from it, each relative step
/// is predicted from Γ(a0) (targets mapped by Γ(a0)·b0⁻¹), so only the local Jacobian matters.
/// Deterministic: same inputs and seed → same plan. Fails (ok = false) if the start is not a
/// stable, valid configuration or if a pose cannot be found within the attempts.
ExcitationPlan plan_excitation(const rod::WireParams& nominal, const geometry::Vec6& a0,
                               const geometry::Pose& b0, const ExcitationOptions& opt);

/// Checks a single candidate: returns true and the predicted state `a_out` if pose `b_target`
/// (in the nominal model's frame),
/// reached from the stable state `a_from`, is predicted stable, non-singular and within the
/// state-step limit (the test used by plan_excitation; exposed for tests).
bool predict_stable(const rod::WireParams& nominal, const geometry::Vec6& a_from,
                    const geometry::Pose& b_target, const ExcitationOptions& opt, geometry::Vec6& a_out);

}  // namespace ftwire::identification
