#pragma once
/// @file Goal shape → goal wrench through a learned SnCAE (ftwire-plan `goal_encoder: FILE`).
/// LibTorch-free header.
///
/// The SnCAE of `ftwire learn train --model sncae` maps m centreline points at equal arc length
/// (t_k = k·L/(m−1), base first, base wire frame, m) to the wire state a = (τ, f) (N·m, N, base
/// wire frame) whose shape they are; its decoder maps a back to m points. A goal shape of a
/// PlanRequest has any number of points, so it is first resampled to the model's m by arc length
/// along its polyline (geometry::resample_equal_arc). The model's own normalisation (mean shape, scale,
/// a mean and σ of its training data) is applied by learning::Model; nothing else is scaled here.
///
/// Only built with LibTorch (FTWIRE_HAVE_LEARNING, the ftwire_learning target).
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/polyline.hpp"
#include "ftwire/geometry/types.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::learning {

using geometry::Vec3;
using geometry::Vec6;

/// A loaded SnCAE model file, callable from several worker threads (calls are serialised).
class GoalEncoder {
 public:
  /// Loads `path`; nullptr and a one-line `error` (naming the file) for a missing or bad file, a
  /// model of another kind than sncae, or metadata without valid wire parameters.
  static std::unique_ptr<GoalEncoder> load(const std::string& path, std::string& error);

  /// "sncae <path>", for logs and PlanResult.reason.
  [[nodiscard]] std::string name() const { return "sncae " + path_; }
  /// m, the model's number of points.
  [[nodiscard]] int points() const { return model_->points(); }
  /// The wire the model was trained on (metadata "wire"): c N·m², L m, radius m.
  [[nodiscard]] const rod::WireParams& wire() const { return wire_; }

  /// Goal wrench a (SI, base wire frame) of a goal shape (≥ 2 points, base first, base wire frame,
  /// m), resampled to points() first. false and a one-line `error` on a bad shape.
  bool encode(const std::vector<Vec3>& shape, Vec6& a, std::string& error) const;
  /// The model's decoded shape of a (points() points, base wire frame, m). false and one line.
  bool decode(const Vec6& a, std::vector<Vec3>& shape, std::string& error) const;

 private:
  GoalEncoder() = default;
  std::unique_ptr<Model> model_;
  std::string path_;
  rod::WireParams wire_;
  mutable std::mutex mutex_;  // one LibTorch call at a time
};

}  // namespace ftwire::learning
