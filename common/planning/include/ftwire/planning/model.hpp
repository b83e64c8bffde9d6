#pragma once
/// @file The planner's view of the wire: forward model, A-space normalisation and shape fit.
///
/// The planning library talks to the wire only through WireModel, so it can run on the analytic
/// Kirchhoff model (make_rod_model, backed by ftwire::rod) or on a learned model later.
/// Frames and units as in DESIGN.md §3: a = (τ, f) in N·m and N in the base wire frame; points
/// and b in the base wire frame, m.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::planning {

using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// What the validity checker needs to know about one wire state a.
struct ModelSample {
  bool ok = false;  ///< false: the model failed (see error)
  std::string error;
  std::vector<Vec3> points;        ///< centreline, base wire frame, m
  Pose tip = Pose::Identity();     ///< b: second gripper's wire frame in the base wire frame
  bool singular = false;           ///< a in the singular set
  bool stable = false;             ///< no conjugate point on (0, L]
  bool self_intersecting = false;  ///< non-adjacent parts closer than 2·radius
};

/// Result of turning a goal shape into a wrench.
struct ShapeFitOutcome {
  bool ok = false;
  std::string error;
  Vec6 a = Vec6::Zero();  ///< fitted wrench, SI
  double rms = 0.0;       ///< RMS point-to-wire distance of the fit, m
};

class WireModel {
 public:
  virtual ~WireModel() = default;
  /// Shape, b and the validity flags of a (SI). Must be callable repeatedly from one thread.
  [[nodiscard]] virtual ModelSample evaluate(const Vec6& a) const = 0;
  /// Dimensionless wrench (rod/metric.hpp): the planner's coordinates.
  [[nodiscard]] virtual Vec6 normalise(const Vec6& a) const = 0;
  [[nodiscard]] virtual Vec6 denormalise(const Vec6& a_hat) const = 0;
  /// Least-squares fit of a wrench to a goal shape (points ordered base first), optionally from a
  /// seed (SI).
  [[nodiscard]] virtual ShapeFitOutcome fit_shape(const std::vector<Vec3>& points,
                                                  const std::optional<Vec6>& seed) const = 0;
  [[nodiscard]] virtual const rod::WireParams& params() const = 0;
};

/// The analytic Kirchhoff model (ftwire::rod::forward with stability and self-intersection tests,
/// `points` centreline points). Defined only when ftwire::rod is built (FTWIRE_PLANNING_HAS_ROD).
std::shared_ptr<WireModel> make_rod_model(const rod::WireParams& params, int points = 50);

/// The gravity-loaded model (ftwire::rod::forward with the weight ρA·g as the distributed load):
/// the shape and tip b of a heavy wire whose base wrench is a. `line_density_kg_m`: ρA (kg/m);
/// `gravity_base`: g in the base wire frame (m/s²) — fixed, i.e. the base gripper's orientation
/// must not change during the plan. The same stability and self-intersection tests as
/// make_rod_model (one model, rod/forward.hpp); only an axial load keeps the singular set; the
/// shape fit is the weightless one. ρA = 0 or g = 0 gives make_rod_model exactly. Use it where a
/// heavy wire sags by more than the collision margin (2 mm Nitinol, 0.82 m: ≈ 25 mm). Throws
/// std::invalid_argument on bad parameters. Defined only when ftwire::rod is built.
std::shared_ptr<WireModel> make_loaded_rod_model(const rod::WireParams& params, double line_density_kg_m,
                                                 const Vec3& gravity_base, int points = 50);

/// Hook for a learned encoder (SnCAE, later issue): maps a goal shape to a wrench, used instead
/// of (or as the seed of) the model's shape fit.
class ShapeEncoder {
 public:
  virtual ~ShapeEncoder() = default;
  /// a (SI) for the shape (points base first, base wire frame, m), nothing if it cannot encode it.
  [[nodiscard]] virtual std::optional<Vec6> encode(const std::vector<Vec3>& shape) const = 0;
  [[nodiscard]] virtual std::string name() const = 0;
};

}  // namespace ftwire::planning
