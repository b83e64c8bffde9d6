#pragma once
/// @file Shape estimation backend: wire state a → wire shape, behind one interface so that the
/// analytic Kirchhoff model (AnalyticBackend) and the learned decoder (learning issue) are
/// interchangeable in `ftwire-shape`.
///
/// Frames and units (DESIGN.md §3): a = (τ1, τ2, τ3, f1, f2, f3), torque first, N·m and N, in
/// the base gripper's wire frame; every output point and pose is in that frame, metres.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/rod/wire_params.hpp"

namespace ftwire::estimation {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

/// One estimated shape.
struct ShapeEstimate {
  bool ok = false;              ///< false: see error (bad input, integrator failure, no model)
  std::string error;            ///< one line when !ok
  std::vector<Vec3> points;     ///< centreline, base wire frame, m; t_k = k·L/(m−1)
  std::vector<Mat3> frames;     ///< body rotation at each point (empty unless requested)
  Pose tip = Pose::Identity();  ///< predicted second-gripper wire frame b in the base frame
  bool stable = false;          ///< equilibrium stable (false when not tested)
  bool singular = false;        ///< a is in the singular set (straight wire, det J ≡ 0)
  /// ∂p_k/∂a at each point (m per N·m, m per N; base wire frame), if options.point_jacobians
  /// (shape_uncertainty.hpp turns them into per-point standard deviations).
  std::vector<Eigen::Matrix<double, 3, 6>> point_jacobians;
};

/// Common options of every backend.
struct ShapeOptions {
  int points = 100;                  ///< m ≥ 2 output points
  bool stability = true;             ///< run the stability test (costs ≈ 5–10× a plain shape)
  bool frames = false;               ///< also return the body frames at the points
  bool self_intersection = false;    ///< analytic backend: check self-contact (slower)
  bool point_jacobians = false;      ///< analytic/loaded backend: also return ∂p_k/∂a (≈ 2× the cost)
  int steps = 0;                     ///< analytic/loaded backend: integrator steps, 0 = default rule
  double line_density_kg_m = 0.0;    ///< loaded backend: mass per length ρA of the wire, kg/m
  Vec3 gravity_base = Vec3::Zero();  ///< loaded backend: gravity in the base wire frame, m/s²
  /// One-line error naming the field, nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Interface of a shape model. Not thread-safe: one backend per worker thread.
class ShapeBackend {
 public:
  virtual ~ShapeBackend() = default;
  /// Model name as published in WireShape.model ("kirchhoff", "sncae", ...).
  [[nodiscard]] virtual std::string model() const = 0;
  /// Replaces the wire parameters (e.g. from the latched WireParams topic). Returns a one-line
  /// error and keeps the previous parameters if `p` is invalid.
  [[nodiscard]] virtual std::optional<std::string> set_params(const rod::WireParams& p) = 0;
  [[nodiscard]] virtual const rod::WireParams& params() const = 0;
  /// Shape for wire state a. Never throws; problems give ok = false.
  virtual ShapeEstimate estimate(const Vec6& a) = 0;
};

/// Creates a backend by name ("analytic", "loaded": LoadedBackend with options.line_density_kg_m
/// and options.gravity_base); nullptr and `error` set for an unknown name or bad
/// options/parameters.
std::unique_ptr<ShapeBackend> make_backend(const std::string& name, const rod::WireParams& params,
                                           const ShapeOptions& options, std::string& error);

}  // namespace ftwire::estimation
