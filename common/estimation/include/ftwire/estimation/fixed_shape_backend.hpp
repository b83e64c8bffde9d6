#pragma once
/// @file The null shape model: one fixed centreline whatever the wire state a (model name
/// "mean": in `ftwire estimate --backend mean`, the mean of the training shapes). A learned model
/// that does not beat it has learned nothing from the F/T; it is the reference of the learning
/// studies (README, "Learned shape models").
#include <vector>

#include "ftwire/estimation/shape_backend.hpp"

namespace ftwire::estimation {

class FixedShapeBackend final : public ShapeBackend {
 public:
  /// `points`: the centreline (≥ 2 points, base wire frame, m), returned for every a;
  /// `params`: the wire, only reported (params()). Throws std::invalid_argument (one line) on
  /// fewer than 2 or non-finite points or invalid parameters.
  FixedShapeBackend(std::vector<Vec3> points, const rod::WireParams& params);

  [[nodiscard]] std::string model() const override { return "mean"; }
  [[nodiscard]] std::optional<std::string> set_params(const rod::WireParams& p) override;
  [[nodiscard]] const rod::WireParams& params() const override { return params_; }
  /// The fixed points for a finite a (ok = false for a non-finite one). tip: translation the last
  /// point, rotation identity (a fixed shape predicts no gripper orientation); stability is not
  /// tested (stable = false), singular = false.
  ShapeEstimate estimate(const Vec6& a) override;

 private:
  std::vector<Vec3> points_;
  rod::WireParams params_;
};

}  // namespace ftwire::estimation
