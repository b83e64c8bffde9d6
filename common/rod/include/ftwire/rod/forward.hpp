#pragma once
/// @file Forward model Φ(a): wire state a = μ(0) → shape, tip pose, Jacobian, stability.
///
/// a = (τ1, τ2, τ3, f1, f2, f3): torque first, N·m and N, in the base gripper's wire frame
/// (origin at the base point, body x along the tangent). ODEs and conventions: DESIGN.md §3.
/// One model for the weightless rod and the rod under a distributed load (its own weight,
/// ForwardOptions::load; equations in ode.hpp): one integrator family, one Jacobian, one
/// stability test. A zero load takes exactly the weightless path.
#include <string>
#include <vector>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod {

/// Integrators of the rod ODEs (integrator.hpp, cvode_integrator.hpp). Error of the fixed-step
/// default against CVODE (rtol 1e-10) on strongly bent and twisted wrenches (λ up to 31), the same as
/// the kLieRk4 rule's:
/// ≤ 5e-7·L in position along the rod, ≤ 2e-6 rad in the frames, ≤ 1e-6 relative in J(L)
/// (checked by the forward test; README error table).
enum class Integrator {
  kLieRk4,  ///< fixed-step Lie-group RK4 (4th order, frames orthonormal), default_steps_rk4()
  kCvode,   ///< SUNDIALS CVODE (adaptive BDF/Adams), the reference
  kLieRk6,  ///< fixed-step 6th order: Butcher RK6 for (μ, M, J), Magnus-6 for q; default
};

struct ForwardOptions {
  int points = 100;               ///< number m of output centreline points, t_k = k·L/(m−1)
  bool jacobian = true;           ///< integrate M, J and return J(L)
  bool stability = true;          ///< det J sign test on (0, L] (implies jacobian)
  bool frames = false;            ///< return the rotation q(t_k) at each point
  bool self_intersection = true;  ///< check non-adjacent parts closer than 2·radius
  bool point_jacobians = false;   ///< return ∂p(t_k)/∂a at each output point (implies jacobian)
  Integrator integrator = Integrator::kLieRk6;
  int steps = 0;  ///< fixed-step count for kLieRk6 / kLieRk4 (and the CVODE output grid);
                  ///< 0 = default_steps() for kLieRk6, default_steps_rk4() for kLieRk4 and
                  ///< kCvode (stability.hpp). With frames, point_jacobians or
                  ///< kCvode the grid is rounded up to a multiple of points − 1 (steps end on
                  ///< the output points); otherwise exactly this many steps are taken and the
                  ///< points are interpolated (quintic Hermite on p, p', p'' at the nodes)
  /// Distributed load w per unit length (N/m) in the base wire frame, e.g. the weight
  /// ρA·g_base (load.hpp). Zero: the weightless model. Needs kLieRk6 or kCvode.
  Vec3 load = Vec3::Zero();
  double rtol = 1e-8;   ///< CVODE relative tolerance
  double atol = 1e-10;  ///< CVODE absolute tolerance
};

struct ForwardResult {
  bool ok = false;  ///< false: see error (bad input or integrator failure)
  std::string error;
  std::vector<Vec3> points;      ///< centreline in the base wire frame, m
  std::vector<Mat3> frames;      ///< R(t_k) base→body rotation (if requested)
  Pose tip = Pose::Identity();   ///< q(L) = b, second gripper's wire frame in base frame
  Mat6 jacobian = Mat6::Zero();  ///< J(L): δb (ω, v) ≈ J δa, right/body twist of q(L)
  Mat6 dmu_da = Mat6::Zero();    ///< M(L) = ∂μ(L)/∂a (if jacobian)
  double energy = 0.0;           ///< ∫ ½ τ·Kτ − w·p dt: elastic + load potential, J (ode.hpp)
  /// ∂p(t_k)/∂a (m per N·m, m per N) in the base frame, if options.point_jacobians.
  std::vector<Eigen::Matrix<double, 3, 6>> point_jacobians;
  Vec6 tip_wrench = Vec6::Zero();        ///< μ(L) in the tip body frame: wrench of the wire's (virtual)
                                         ///< distal part; −μ(L) is what the wire exerts on gripper 2
  std::vector<double> conjugate_points;  ///< refined zeros of det J on (0, L], m (if stability)
  std::vector<double> det_t;             ///< arc lengths of the det J profile, m
  std::vector<double> det;               ///< dimensionless det J at det_t
  double min_singular = 0.0;             ///< smallest singular value of dimensionless J(L)
  bool stable = false;                   ///< det J(t) ≠ 0 on (0, L] (false if not tested)
  int steps = 0;                         ///< integration steps used (fixed-step grid)
  bool singular = false;  ///< a in the singular set (a2, a3, a5, a6 ≈ 0; with a load, only when
                          ///< the load is along the base tangent too)
  bool self_intersecting = false;
};

/// Solves the forward model for wire parameters p and base wrench a. Never throws on bad
/// input: returns ok = false with a one-line error.
ForwardResult forward(const WireParams& p, const Vec6& a, const ForwardOptions& opt = {});

/// True if a is in the singular set (DESIGN.md §3), tested on the dimensionless wrench.
bool is_singular(const WireParams& p, const Vec6& a);
/// The same under a distributed load w (N/m, base frame): only an axial load keeps it singular.
bool is_singular(const WireParams& p, const Vec6& a, const Vec3& load);

}  // namespace ftwire::rod
