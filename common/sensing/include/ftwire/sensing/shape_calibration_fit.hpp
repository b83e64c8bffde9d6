#pragma once
/// @file Calibration fitted in SHAPE space (issue #14): choose the calibration a = cal(w) (and
/// shared model parameters φ, e.g. the wire's weight per length in the base wire frame) that
/// minimises the marker error of the model shape of the calibrated wrench directly,
///
///     C(θ, φ) = 1/(N·K̄·σ²) Σ_n ρ_n(‖r_n(cal_θ(w_n), φ)‖²) + λ ‖θ̃ − θ̃₀‖²,
///
/// r_n the stacked residuals (closest model point − marker, m, 3 per marker) of sample n, σ the
/// marker scale (options, m), K̄ the mean marker count, ρ_n a Huber loss on the sample's marker
/// RMS (options.huber_m; off by default), θ̃ the calibration's coefficients in scaled units
/// (below) and θ̃₀ the start (the wrench-space fit), λ = options.prior_weight. A wrench-space
/// fit (calibration_fit.hpp) weighs every axis of a alike; the markers barely constrain some of
/// them and the shape is steep in others (J: 0.2 N of force moves a 2 mm wire by centimetres), so
/// this fit spends the calibration's freedom where the shape is sensitive.
///
/// Parametrisation: a = S · B̃ · (D⁻¹ φ(w)), φ(w) = (w, [21 products m(w) if quadratic], 1) the
/// features, D the features' RMS over the samples, S = options.wrench_scale (N·m ×3, N ×3; e.g.
/// rod::denormalise(params, 1) so that B̃ maps to the dimensionless â); θ̃ = vec(B̃). A unit change
/// of θ̃ moves a typical sample's â by O(1).
///
/// Levenberg–Marquardt (Gauss–Newton with multiplicative damping) on (θ̃, φ): the callback gives
/// per sample ∂r/∂a (the rod model's point Jacobians, normal part) and ∂r/∂φ, and ∂a/∂θ̃ is the
/// Kronecker product of S and the scaled features. Rod-independent: the callback is
/// rod_shape_residual.hpp in production, a synthetic model in tests.
#include <functional>
#include <string>
#include <vector>

#include "ftwire/sensing/calibration.hpp"

namespace ftwire::sensing {

/// One sample's residuals and their derivatives at (a, φ).
struct ShapeResidual {
  bool ok = false;          ///< false: the model could not be evaluated (see error)
  std::string error;        ///< one line when !ok
  Eigen::VectorXd r;        ///< 3K stacked (model point − marker), m, base wire frame
  Eigen::MatrixXd dr_da;    ///< 3K × 6, m per N·m (cols 0–2) and m per N (cols 3–5)
  Eigen::MatrixXd dr_dphi;  ///< 3K × P, m per unit of φ (as the callback defines φ)
};

/// Model shape residuals for base wrench a (N·m, N, base wire frame), model parameters φ (the
/// callback's units) and finite markers (base wire frame, m). With `jacobians` false only r is
/// needed. Must not throw.
using ShapeResidualFn = std::function<ShapeResidual(const Vec6& a, const Eigen::VectorXd& phi,
                                                    const std::vector<Vec3>& markers, bool jacobians)>;

/// One training sample: the sensor wrench and its markers.
struct ShapeCalibrationSample {
  Vec6 raw = Vec6::Zero();    ///< sensor wrench in the WIRE frame (pipeline without calibration), N·m, N
  std::vector<Vec3> markers;  ///< finite marker positions, base wire frame, m
};

struct ShapeCalibrationOptions {
  bool quadratic = false;  ///< fit a QuadraticCalibration (168 coefficients) instead of a linear one (42)
  Vec6 wrench_scale = Vec6::Ones();  ///< S: N·m ×3, N ×3 per unit of the scaled wrench
  double marker_scale_m = 1e-3;      ///< σ, m: one unit of cost = σ RMS at every marker
  double prior_weight = 0.0;         ///< λ ≥ 0 on ‖θ̃ − θ̃₀‖² (0: none)
  double huber_m = 0.0;              ///< Huber threshold on a sample's marker RMS, m (0: plain least squares)
  int max_iterations = 30;  ///< LM iterations (each = one model evaluation with Jacobians per sample)
  double relative_tolerance = 1e-6;  ///< stop when an accepted step lowers C by less than this fraction
  /// Called after every iteration (iteration, cost, marker RMS over all samples in m); may be empty.
  std::function<void(int, double, double)> progress;
};

struct ShapeCalibrationResult {
  bool ok = false;
  std::string error;                           ///< one line when !ok
  bool quadratic = false;                      ///< which of the two calibrations below is the result
  LinearCalibration linear;                    ///< the fit when !quadratic
  QuadraticCalibration quadratic_calibration;  ///< the fit when quadratic
  Eigen::VectorXd phi;                         ///< fitted model parameters (callback's units)
  double initial_cost = 0.0;                   ///< C at the start
  double cost = 0.0;                           ///< C at the end
  double initial_rms_m = 0.0;        ///< marker RMS over all used samples and markers at the start, m
  double rms_m = 0.0;                ///< the same at the end, m
  std::vector<double> sample_rms_m;  ///< per input sample at the end, m (NaN: not used)
  std::size_t used = 0;              ///< samples the model could evaluate at the start
  int iterations = 0;
  /// The fitted calibration as the interface (points into this result).
  [[nodiscard]] const Calibration& calibration() const {
    return quadratic ? static_cast<const Calibration&>(quadratic_calibration) : linear;
  }
};

/// Shape-space fit from a linear start (options.quadratic false: linear result; true: the
/// start's quadratic terms are zero). φ₀: start of the model parameters (size P, may be 0).
/// Samples the callback fails on at the start are left out (counted by `used`). Never throws.
ShapeCalibrationResult fit_shape_calibration(const std::vector<ShapeCalibrationSample>& samples,
                                             const LinearCalibration& start, const Eigen::VectorXd& phi0,
                                             const ShapeResidualFn& model,
                                             const ShapeCalibrationOptions& options = {});
/// The same from a quadratic start (the result is quadratic).
ShapeCalibrationResult fit_shape_calibration(const std::vector<ShapeCalibrationSample>& samples,
                                             const QuadraticCalibration& start, const Eigen::VectorXd& phi0,
                                             const ShapeResidualFn& model,
                                             const ShapeCalibrationOptions& options = {});

}  // namespace ftwire::sensing
