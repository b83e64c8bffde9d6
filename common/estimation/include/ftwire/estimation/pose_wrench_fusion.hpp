#pragma once
/// @file The wire state that agrees best with both measurements: the averaged wrench ã from the
/// F/T sensor and the measured pose b of the second gripper (arm kinematics or motion capture).
///
/// Why: the wrench alone fixes the shape, but on a soft wire its noise is large in the model's
/// units (Nitinol 2 mm × 820 mm: σ_f = 0.05 N is 0.6 in the normalised metric per sample), while
/// the pose says where the wire ends to a millimetre. The model ties the two, b = Γ(a) (the tip
/// pose of the equilibrium with base wrench a, rod::forward), so the maximum a-posteriori state
///
///     â = argmin (a − ã)ᵀ Σ_a⁻¹ (a − ã) + r(a)ᵀ Σ_b⁻¹ r(a),   r(a) = log(Γ(a)⁻¹ b) (body twist)
///
/// uses each where it is precise. Σ_b → ∞ gives ã back; Σ_b → 0 gives the equilibrium at b
/// (rod::shoot) on the branch of ã. Solved by Gauss–Newton through J(a) = ∂b/∂a (right/body
/// twist), in the normalised coordinates of rod/metric.hpp, with step halving on the cost.
/// The posterior covariance is the inverse Gauss–Newton Hessian (linearised at â).
///
/// Frames and units: a, ã in the base gripper's wire frame, (N·m, N); b is the second gripper's
/// wire frame in the base wire frame (m); Σ_a in (N·m, N)²; Σ_b on the body twist (ω rad, v m)
/// of the second gripper's wire frame.
#include <optional>
#include <string>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::estimation {

using geometry::Mat6;
using geometry::Pose;
using geometry::Vec6;

/// The two measurements and their covariances.
struct FusionInput {
  Vec6 wrench = Vec6::Zero();          ///< ã: averaged wire state, N·m and N, base wire frame
  Mat6 wrench_cov = Mat6::Identity();  ///< Σ_a of ã (of the mean, not of one sample), (N·m, N)²
  Pose pose = Pose::Identity();        ///< b: measured second-gripper wire frame in the base frame
  Mat6 pose_cov = Mat6::Identity();    ///< Σ_b on the body twist of b, (rad, m)²
};

struct FusionOptions {
  /// The model Γ: its `load` (N/m, base frame) and `steps` are used; J is always integrated,
  /// points, stability and self-intersection are not computed here.
  rod::ForwardOptions forward{};
  /// Gauss–Newton start (N·m, N), e.g. the previous estimate; ã when empty.
  std::optional<Vec6> seed;
  int max_iterations = 12;
  double step_tolerance = 1e-7;  ///< stop when the normalised step is shorter
  double max_step = 0.5;         ///< longest normalised step of one iteration (stays on a branch)
  /// χ² (6 degrees of freedom) above which the measurements disagree (`consistent` false):
  /// 22.46 is the 0.999 quantile. A contact or a model error shows up here.
  double chi2_threshold = 22.46;
};

struct FusionResult {
  bool ok = false;
  std::string error;                  ///< one line when !ok
  Vec6 a = Vec6::Zero();              ///< â, N·m and N, base wire frame
  Mat6 covariance = Mat6::Zero();     ///< posterior covariance of â, (N·m, N)²
  double chi2 = 0.0;                  ///< cost at â (Mahalanobis, both terms)
  bool consistent = false;            ///< chi2 ≤ chi2_threshold
  Vec6 pose_residual = Vec6::Zero();  ///< r(â) = log(Γ(â)⁻¹ b), (rad, m)
  double wrench_residual = 0.0;       ///< ‖normalise(â) − normalise(ã)‖ (normalised metric)
  double resolution = 0.0;            ///< √(trace of â's covariance in the normalised metric)
  int iterations = 0;
  int evaluations = 0;  ///< forward integrations
};

/// Fuses the measurements for wire parameters p. Never throws: bad input (non-finite values, a
/// covariance that is not symmetric positive definite, invalid p) or an integration failure give
/// ok = false with a one-line error. Without convergence in max_iterations the best point so far
/// is returned with ok = true (its cost is the reported chi2).
FusionResult fuse_pose_wrench(const rod::WireParams& p, const FusionInput& in, const FusionOptions& opt = {});

/// Σ_b of a pose known to σ_rotation (rad) and σ_translation (m) per axis (diagonal).
Mat6 pose_covariance(double sigma_rotation_rad, double sigma_translation_m);

}  // namespace ftwire::estimation
