#pragma once
/// @file The rod model as ShapeResidualFn for the shape-space calibration fit
/// (shape_calibration_fit.hpp). Header-only, like rod_model_wrench.hpp: include it only from a
/// target that links ftwire::rod (interface target ftwire::sensing_rod), so that ftwire::sensing
/// itself never depends on the rod model.
///
/// Residual of marker x (base wire frame, m): r = p*(a) − x, p* the closest point of the model
/// centreline polyline (`points` nodes at t_j = j·L/(points − 1), no ordering rule: the metric of
/// `ftwire estimate`). ∂r/∂a interpolates the rod's point Jacobians ∂p(t_j)/∂a at the foot and,
/// for a foot inside a segment, keeps only their part normal to the segment (sliding along the
/// wire does not change the distance: envelope theorem).
///
/// Model parameters φ (all dimensionless, in this order, each only if enabled):
///   - load (3): φ_w = w·L0³/c2 with w = ρA·g (N/m, BASE WIRE frame) the wire's weight per length,
///     assumed constant in the base wire frame (the base gripper does not turn);
///   - length (1): L = L0·(1 + φ_L);
///   - torsion (1): c1 = c1_0·exp(φ_c).
/// Their derivatives are forward differences (step fd_step) on the same integration grid.
#include <cmath>
#include <string>
#include <vector>

#include "ftwire/rod/closest_point.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/sensing/shape_calibration_fit.hpp"

namespace ftwire::sensing {

struct RodShapeResidualOptions {
  int points = 51;                 ///< centreline nodes used for the closest points
  bool load = false;               ///< φ includes the weight per length (3 entries)
  bool length = false;             ///< φ includes the relative length change (1 entry)
  bool torsion = false;            ///< φ includes log(c1 / c1_0) (1 entry)
  double fd_step = 1e-5;           ///< forward-difference step in φ (dimensionless)
  Vec3 fixed_load = Vec3::Zero();  ///< weight per length (N/m, base wire frame) when !load
  /// Number of φ entries these options define.
  [[nodiscard]] int parameters() const { return (load ? 3 : 0) + (length ? 1 : 0) + (torsion ? 1 : 0); }
};

/// Wire parameters and load (N/m, base wire frame) for φ.
inline void rod_model_of(const rod::WireParams& nominal, const RodShapeResidualOptions& o,
                         const Eigen::VectorXd& phi, rod::WireParams& p, Vec3& load) {
  p = nominal;
  load = o.fixed_load;
  Eigen::Index k = 0;
  if (o.load) {
    load = phi.segment<3>(k) * nominal.c(1) / (nominal.L * nominal.L * nominal.L);
    k += 3;
  }
  if (o.length) p.L = nominal.L * (1.0 + phi(k++));
  if (o.torsion) p.c(0) = nominal.c(0) * std::exp(phi(k++));
}

/// φ for a weight per length `load` (N/m, base wire frame) and the nominal length and torsion.
inline Eigen::VectorXd rod_phi_for(const rod::WireParams& nominal, const RodShapeResidualOptions& o,
                                   const Vec3& load) {
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(o.parameters());
  if (o.load) phi.head<3>() = load * nominal.L * nominal.L * nominal.L / nominal.c(1);
  return phi;
}

inline ShapeResidualFn make_rod_shape_residual(const rod::WireParams& nominal,
                                               const RodShapeResidualOptions& o) {
  return [nominal, o](const Vec6& a, const Eigen::VectorXd& phi, const std::vector<Vec3>& markers,
                      bool jacobians) {
    ShapeResidual out;
    if (phi.size() != o.parameters()) {
      out.error = "rod shape residual: phi has " + std::to_string(phi.size()) + " entries, expected " +
                  std::to_string(o.parameters());
      return out;
    }
    rod::WireParams p;
    Vec3 load;
    rod_model_of(nominal, o, phi, p, load);
    if (auto e = p.validate()) {
      out.error = "rod shape residual: " + *e;
      return out;
    }
    rod::ForwardOptions fo;
    fo.points = o.points;
    fo.stability = false;
    fo.self_intersection = false;
    fo.jacobian = jacobians;
    fo.point_jacobians = jacobians;
    fo.frames = true;  // steps end on the output points, with or without Jacobians (same grid for FD)
    fo.load = load;
    const rod::ForwardResult base = rod::forward(p, a, fo);
    if (!base.ok || !base.tip.matrix().allFinite()) {
      out.error = base.ok ? "rod shape residual: diverged" : "rod shape residual: " + base.error;
      return out;
    }
    const auto K = static_cast<Eigen::Index>(markers.size());
    out.r.resize(3 * K);
    std::vector<rod::ClosestPoint> feet(markers.size());
    for (std::size_t k = 0; k < markers.size(); ++k) {
      feet[k] = rod::closest_point(base.points, markers[k], 0);
      out.r.segment<3>(3 * static_cast<Eigen::Index>(k)) = feet[k].point - markers[k];
    }
    out.ok = out.r.allFinite();
    if (!out.ok) out.error = "rod shape residual: not finite";
    if (!jacobians || !out.ok) return out;
    // Normal projector at each foot (identity at a node).
    std::vector<Mat3> proj(markers.size(), Mat3::Identity());
    for (std::size_t k = 0; k < markers.size(); ++k) {
      const auto i = static_cast<std::size_t>(feet[k].segment);
      const double s = feet[k].fraction;
      if (s > 0.0 && s < 1.0) {
        const Vec3 d = base.points[i + 1] - base.points[i];
        if (d.squaredNorm() > 0.0) {
          const Vec3 t = d.normalized();
          proj[k] -= t * t.transpose();
        }
      }
    }
    out.dr_da.resize(3 * K, 6);
    for (std::size_t k = 0; k < markers.size(); ++k) {
      const auto i = static_cast<std::size_t>(feet[k].segment);
      const double s = feet[k].fraction;
      const Eigen::Matrix<double, 3, 6> Jp =
          (1.0 - s) * base.point_jacobians[i] + s * base.point_jacobians[i + 1];
      out.dr_da.middleRows<3>(3 * static_cast<Eigen::Index>(k)) = proj[k] * Jp;
    }
    out.dr_dphi.resize(3 * K, phi.size());
    rod::ForwardOptions fd = fo;
    fd.jacobian = false;
    fd.point_jacobians = false;
    fd.steps = base.steps;
    for (Eigen::Index j = 0; j < phi.size(); ++j) {
      Eigen::VectorXd ph = phi;
      ph(j) += o.fd_step;
      rod::WireParams pj;
      Vec3 lj;
      rod_model_of(nominal, o, ph, pj, lj);
      fd.load = lj;
      const rod::ForwardResult rj = rod::forward(pj, a, fd);
      if (!rj.ok || rj.points.size() != base.points.size()) {
        out.ok = false;
        out.error = "rod shape residual: model-parameter difference failed";
        return out;
      }
      for (std::size_t k = 0; k < markers.size(); ++k) {
        const auto i = static_cast<std::size_t>(feet[k].segment);
        const double s = feet[k].fraction;
        const Vec3 foot = (1.0 - s) * rj.points[i] + s * rj.points[i + 1];
        out.dr_dphi.block<3, 1>(3 * static_cast<Eigen::Index>(k), j) =
            proj[k] * (foot - feet[k].point) / o.fd_step;
      }
    }
    return out;
  };
}

}  // namespace ftwire::sensing
