#pragma once
/// @file Parameters of the closed-loop wire controller (thesis §4.1.3): gain, per-step limits,
/// averaging, stop rule, workspace box and the safety prediction.
///
/// Every distance in A is the normalised metric of rod/metric.hpp (â = (τ·L/c2, f·L²/c2),
/// dimensionless), the one planning and the tests use, so tolerances mean the same for every wire.
#include <optional>
#include <string>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::control {

using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// Per-step limits on the gripper motion δb = (ω, v). A step over either limit is scaled as a
/// whole (direction kept), so the controller never turns a commanded twist into another one.
struct StepLimits {
  double max_translation = 0.02;  ///< ‖v‖ bound per step, m (0.02 m ≈ L/40 for the 0.82 m wire)
  double max_rotation = 0.10;     ///< ‖ω‖ bound per step, rad
};

/// Axis-aligned box in the base gripper's wire frame that the second gripper's origin (the
/// translation of b) must stay in; a step whose target leaves it is refused (safety stop).
struct WorkspaceBox {
  bool enabled = true;
  Vec3 min{-1.0, -1.0, -1.0};  ///< m, base wire frame
  Vec3 max{1.0, 1.0, 1.0};     ///< m, base wire frame
};

/// How the safety check predicts the configuration a step leads to.
enum class Prediction {
  /// a_{i+1} ≈ ã_i + J⁻¹δb_i. With δb_i = s·K·J(a_t − ã_i) (s the limit scale) this is exactly
  /// ã_i + s·K·(a_t − ã_i), so no inverse is formed (valid near the singular set, too). Cheap.
  kLinear,
  /// Shoot for the step's target Γ(ã_i)·exp(δb_i) from the linear prediction (rod::shoot):
  /// the model's own equilibrium at the commanded pose. ~10× the cost of kLinear.
  kShoot,
};

/// The weight the controller's model includes (forward_model.hpp). Inactive (the weightless
/// Kirchhoff rod) when ρA = 0 or g = 0.
struct Loading {
  double line_density_kg_m = 0.0;    ///< ρA, kg/m
  Vec3 gravity_base = Vec3::Zero();  ///< g in the base wire frame, m/s² (fixed during a task)
  [[nodiscard]] bool active() const { return line_density_kg_m > 0.0 && gravity_base.squaredNorm() > 0.0; }
  /// One line if ρA < 0, ρA or g not finite, or |g| > 1000 m/s².
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// A closed-loop step shortened by the reach to less than this fraction of itself stops the task.
inline constexpr double kMinReachStep = 0.01;

struct ControllerConfig {
  double gain = 0.2;  ///< K in δb = K·J(ã)(a_g − ã); 0 < K < 2 (error × (1 − K) per step)
  StepLimits limits;  ///< per-step bounds on δb
  int samples = 5;    ///< n wire-state samples averaged into ã before each step
  /// > samples: adaptive averaging (wrench_averager.hpp) up to this many samples, stopping once
  /// the standard error of ã is below target_resolution; 0: exactly `samples`.
  int max_samples = 0;
  double target_resolution = 0.0;  ///< adaptive averaging: wanted √trace Σ_ã, normalised metric
  /// > samples: near the goal (error < 3·max(ε, z·σ along it)) the feedback after a step
  /// averages this many samples: the noise matters only there, so the soft wire's long averages
  /// are not paid on the way. 0: always `samples`.
  int refine_samples = 0;
  double tolerance = 0.02;  ///< ε: success when ‖a_g − ã‖ < ε (normalised A metric)
  /// The stop rule knows the feedback's covariance: with r the σ of ã along the error a_g − ã
  /// (normalised metric), the tolerance is max(ε, z·r), since the error is then not told from
  /// noise; the step chases only the part of the error beyond r (a_g − ã shrunk by r, never past
  /// ã). Along, not the whole covariance: the pose fixes most directions of a, and the few it
  /// leaves loose must not stop a controller whose error lies in well-measured ones. 0: plain ε.
  double resolution_z = 2.0;
  double waypoint_tolerance = 0.1;  ///< path tracking: advance when within this of a waypoint
  int max_steps = 200;              ///< step budget (gripper commands) of one task
  WorkspaceBox workspace;
  /// Reach, a fraction of the model's L in (0, 1]: a step whose target pose would put the second
  /// gripper farther than max_reach·L from the base is shortened to stay within (direction
  /// kept, step_limits.hpp reach_scale); one that cannot move at all without leaving it (less
  /// than kMinReachStep of itself) stops the task (`workspace: beyond reach …`). An inextensible
  /// wire holds its ends at most L apart: the default 1 refuses only what no wire allows (a
  /// linearised step can aim past L); below 1 keeps the wire off taut (the simulated arm refuses
  /// beyond 0.98, sim/arm.hpp).
  double max_reach = 1.0;
  bool check_stability = true;  ///< refuse a step whose predicted configuration is unstable
  /// With check_stability: out of a measured state the model itself calls unstable, accept steps
  /// that move the conjugate point away from the base (safety.hpp). Off by default: near a
  /// physical fold such a step can snap the wire; without it the arm stays where it is.
  bool stability_recovery = false;
  Prediction prediction = Prediction::kLinear;
  int open_loop_points = 20;  ///< poses on the straight line of an open-loop task (≥ 2)
  Loading loading;            ///< the model's weight: J, Γ, stability and the open loop use it

  /// One line naming the first invalid field, or nothing.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Optional per-task overrides (a TaskRequest's gain / tolerance / max_steps; 0 = default).
struct Overrides {
  std::optional<double> gain;
  std::optional<double> tolerance;
  std::optional<int> max_steps;
};

/// The config with the overrides applied (not validated).
ControllerConfig apply(const ControllerConfig& base, const Overrides& o);

}  // namespace ftwire::control
