#pragma once
/// @file Search box for η = (c1, c2, c3, L) and the log-space parameter vector θ used by the
/// optimisers.
///
/// Why log-space: stiffnesses of interest span two decades (soft cable to 3 mm Nitinol) and
/// only positive values are physical; in θ = log η one PSO velocity or one LM step means the
/// same *relative* change for every parameter, and the curvature is unit-free.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::identification {

/// Box bounds on η from configuration. All values > 0, min < max.
struct Bounds {
  Eigen::Vector3d c_min{0.005, 0.005, 0.005};  ///< lower stiffness bounds (c1, c2, c3), N·m²
  Eigen::Vector3d c_max{1.0, 1.0, 1.0};        ///< upper stiffness bounds (c1, c2, c3), N·m²
  double L_min = 0.2;                          ///< lower length bound, m
  double L_max = 1.5;                          ///< upper length bound, m

  /// Error message if a bound is non-finite, ≤ 0, or min ≥ max; nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Maps between physical η and the optimisation vector θ.
///
/// General wire: θ = (log c1, log c2, log c3, log L), dimension 4.
/// Round wire (c2 = c3): θ = (log c1, log c23, log L), dimension 3; c2 = c3 = exp(θ1) and the
/// c3 bounds are the intersection of the c2 and c3 bounds.
class Parameterisation {
 public:
  Parameterisation(const Bounds& bounds, bool round);

  [[nodiscard]] int dimension() const { return round_ ? 3 : 4; }
  [[nodiscard]] bool round() const { return round_; }
  /// θ bounds (log of the physical bounds).
  [[nodiscard]] const Eigen::VectorXd& lower() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upper() const { return upper_; }

  /// η = (c1, c2, c3, L) in N·m², N·m², N·m², m from θ.
  [[nodiscard]] Eigen::Vector4d eta(const Eigen::VectorXd& theta) const;
  /// θ from η (c2 and c3 averaged geometrically for a round wire). No clamping.
  [[nodiscard]] Eigen::VectorXd theta(const Eigen::Vector4d& eta) const;
  /// Wire parameters for the rod model (u_rest = 0, default radius).
  [[nodiscard]] rod::WireParams params(const Eigen::VectorXd& theta) const;
  /// ∂η/∂θ (4 × dimension): η_j · (1 if η_j depends on θ_k).
  [[nodiscard]] Eigen::MatrixXd eta_jacobian(const Eigen::VectorXd& theta) const;

  /// Unit cube [0,1]^d (PSO coordinates) ↔ θ, affine.
  [[nodiscard]] Eigen::VectorXd from_unit(const Eigen::VectorXd& u) const;
  [[nodiscard]] Eigen::VectorXd to_unit(const Eigen::VectorXd& theta) const;
  /// Clamps θ into the box.
  [[nodiscard]] Eigen::VectorXd clamp(const Eigen::VectorXd& theta) const;

 private:
  bool round_;
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
};

}  // namespace ftwire::identification
