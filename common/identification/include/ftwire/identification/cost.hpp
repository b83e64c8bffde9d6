#pragma once
/// @file The identification cost: which one, how residuals are weighted, how the model is run.
///
/// Both costs produce a residual vector r(η) of twists (rotation first, DESIGN.md §3) and the
/// cost is ‖r‖². Rotation and translation are mixed by **one documented weighting** used by both:
///
///     r = (ω [rad], v [m] / ℓ)        ℓ = CostOptions::length_scale_m
///
/// i.e. ℓ metres of translation weigh as much as 1 rad of rotation. Default ℓ = 0 means "the
/// geometric centre of the L bounds, √(L_min·L_max)": a rotation θ of the second gripper moves
/// points at a lever arm of order L by θ·L, so with ℓ ≈ L both parts of a twist carry similar
/// information. ℓ is fixed per estimator — deliberately **not** the current candidate L, or the
/// optimiser could shrink the translation residuals by growing L.
#include <Eigen/Core>
#include <span>
#include <string>

#include "ftwire/identification/gravity.hpp"
#include "ftwire/identification/sample.hpp"
#include "ftwire/rod/forward.hpp"

namespace ftwire::identification {

enum class CostKind {
  /// Σ_i ‖J_η(ã*_i)·δã_i − δb̃_i‖², δã_i = ã_{i+1} − ã_i, δb̃_i = log(b̃_i⁻¹ b̃_{i+1}) (thesis
  /// eq. 4.6). Needs the model Jacobian; insensitive to constant offsets of ã or b̃.
  kDifferential,
  /// Σ_i ‖log(Γ_η(ã_i)⁻¹ b̃_i)‖²: predicted against measured tip pose. Needs only the tip pose.
  kAbsolute,
};

/// Where the differential cost evaluates J_η between two samples.
enum class JacobianPoint {
  /// J_η(½(ã_i + ã_{i+1})): the midpoint rule. The model error of a finite step is O(‖δa‖³)
  /// (the first-order BCH commutator term cancels too), so noise-free data are fitted exactly
  /// to that order even with steps of tens of per cent of the wrench. Default.
  kMidpoint,
  /// J_η(ã_i) as written in the thesis: model error O(‖δa‖²), biased for large steps.
  kStart,
};

/// Absolute cost only: a slowly varying offset of the measured wire state (sensor drift, a
/// residual tare error) solved for and removed at every evaluation (variable projection).
///
/// With ã_i = a_i + o(t_i) and Γ(ã − o) ≈ Γ(ã)·exp(−J o), the residual of sample i becomes
/// r_i + J_i·o to first order; the o that minimises Σ‖r_i + J_i o‖² is linear least squares, so
/// the cost is ‖(I − P_A) r‖² with P_A the projector on the columns of A = [J_i] (constant) or
/// [J_i, J_i·(t_i − t̄)/T] (linear in time; t̄ the mean and T the span of the sample times).
/// This gives the absolute cost the differential cost's insensitivity to offsets without its
/// differencing of noise; it needs J at every sample (the cost of the differential cost).
enum class WrenchOffset {
  kNone,      ///< no offset (default)
  kConstant,  ///< one constant 6-vector o (N·m, N)
  kLinear,    ///< o(t) = o0 + o1·(t − t̄)/T, drift linear in time
};

/// Absolute cost only: errors-in-variables weighting. The wire state is measured with noise
/// (σ_τ, σ_f) and the pose with (σ_ω, σ_p); to first order the pose residual of sample i then has
/// covariance C_i = J_i Σ_a J_iᵀ + Σ_b (weighted units of cost.hpp), and the residual is
/// whitened, r_i ← L_i⁻¹ r_i with L_i L_iᵀ = C_i (generalised least squares: a sample in a soft
/// configuration, where wrench noise moves the predicted pose far, weighs less).
struct NoiseWeighting {
  bool enabled = false;
  double torque_Nm = 1e-3;      ///< σ of each torque component of ã, N·m
  double force_N = 0.02;        ///< σ of each force component of ã, N
  double rotation_rad = 1e-3;   ///< σ of each rotation component of b̃, rad
  double translation_m = 5e-4;  ///< σ of each translation component of b̃, m
  /// Huber threshold δ on each sample's whitened residual norm q_i (dimensionless; 0 = plain
  /// least squares). A sample with q_i > δ counts 2δq_i − δ² instead of q_i², so one bad
  /// sample (a wrench averaged over a motion, a disturbed rest) cannot pull the estimate to a
  /// bound. δ = 5 is beyond the 99.9 % point of a good sample (χ² with 6 dof: q ≤ 4.7).
  double huber_delta = 5.0;
};

struct CostOptions {
  CostKind kind = CostKind::kAbsolute;
  JacobianPoint jacobian_point = JacobianPoint::kMidpoint;
  /// ℓ in r = (ω, v/ℓ), m. 0 = √(L_min·L_max) of the estimator's bounds (resolved by the
  /// Estimator; the free functions below need ℓ > 0).
  double length_scale_m = 0.0;
  /// Fixed-step count of the Lie RK4 integrator per model evaluation (0 = rod default). The
  /// integrator is fixed-step so the cost is a smooth function of η (finite differences work).
  int integrator_steps = 0;
  /// The wire's own weight in the model (gravity.hpp); off by default (gravity-free model).
  GravityModel gravity{};
  /// Offset of ã removed by projection (absolute cost only; see WrenchOffset).
  WrenchOffset wrench_offset = WrenchOffset::kNone;
  /// Errors-in-variables weighting (absolute cost only; see NoiseWeighting).
  NoiseWeighting noise{};
};

/// Number of residual entries for n samples (6·(n−1) differential, 6·n absolute; 0 if n = 0).
int residual_count(CostKind kind, int samples);

/// Rod-model options the costs use (no shape points, stability or self-intersection checks;
/// Jacobian only when `jacobian`).
rod::ForwardOptions model_options(const CostOptions& opt, bool jacobian);

/// Residuals of the cost selected by opt.kind (see differential_cost.hpp, absolute_cost.hpp).
/// Returns false if the rod model failed.
bool residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
               Eigen::VectorXd& r);

}  // namespace ftwire::identification
