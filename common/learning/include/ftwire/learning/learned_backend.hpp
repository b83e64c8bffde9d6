#pragma once
/// @file The learned shape backend (`ftwire estimate --backend learned`, model name
/// "learned-<kind>"): a model file of `ftwire learn train` behind estimation::ShapeBackend. The
/// wire parameters come from the model's metadata; the hybrid rebuilds its physics backend
/// (analytic, or loaded with the recorded ρA and g_base) from it and adds the learned
/// correction. The model's m points are resampled to ShapeOptions::points along the polyline
/// (linear in the point index: the same polyline, so the marker error is unchanged).
#include <memory>

#include "ftwire/estimation/shape_backend.hpp"
#include "ftwire/learning/model.hpp"

namespace ftwire::learning {

class LearnedBackend final : public estimation::ShapeBackend {
 public:
  /// Loads `path`. nullptr and a one-line `error` for a bad file, a lambda model (a pose, not a
  /// shape), or metadata without valid wire parameters / physics backend. `options.points` ≥ 2 output points.
  static std::unique_ptr<LearnedBackend> load(const std::string& path,
                                              const estimation::ShapeOptions& options, std::string& error);
  ~LearnedBackend() override;

  [[nodiscard]] std::string model() const override;
  /// Accepted for every kind; only the hybrid's physics shape depends on it (the networks keep
  /// what they learned for the training wire).
  [[nodiscard]] std::optional<std::string> set_params(const rod::WireParams& p) override;
  [[nodiscard]] const rod::WireParams& params() const override { return params_; }
  /// Shape for the (calibrated) wrench a; ok = false with one line on non-finite a or a failed
  /// physics shape. `stable` is not tested (false), `tip` is the last point with identity rotation.
  estimation::ShapeEstimate estimate(const Vec6& a) override;

  [[nodiscard]] const Model& learned() const { return *model_; }
  /// The hybrid's physics backend (nullptr for the other kinds).
  [[nodiscard]] estimation::ShapeBackend* physics() const { return physics_.get(); }

 private:
  LearnedBackend() = default;
  std::unique_ptr<Model> model_;
  std::unique_ptr<estimation::ShapeBackend> physics_;
  rod::WireParams params_;
  estimation::ShapeOptions options_;
};

/// Wire parameters from a model's metadata ("wire": {"c": [c1, c2, c3], "L": L, "radius": r}).
std::optional<std::string> wire_from_metadata(const nlohmann::json& meta, rod::WireParams& out);

/// Model::load(path, error, expected) and the wire it was trained on (wire_from_metadata, into
/// `wire`): what every user of a model file needs first. nullptr and a one-line `error` naming the
/// file for a bad file, a model of another kind than `expected`, or metadata without a valid wire.
std::unique_ptr<Model> load_with_wire(const std::string& path, std::optional<ModelKind> expected,
                                      rod::WireParams& wire, std::string& error);

/// The physics backend recorded in a model's metadata ("physics": {"backend": "analytic" |
/// "loaded", "rho_a": kg/m, "gravity_base": [gx, gy, gz] m/s²}) for `points` output points.
std::unique_ptr<estimation::ShapeBackend> physics_from_metadata(const nlohmann::json& meta,
                                                                const rod::WireParams& wire, int points,
                                                                std::string& error);

}  // namespace ftwire::learning
