#pragma once
/// @file Wire state → second gripper's pose through a learned Λ (ftwire-plan `pose_model: FILE`).
/// LibTorch-free header.
///
/// The lambda model of `ftwire learn train --model lambda` maps a = (τ, f) (N·m, N, base wire
/// frame) to the pose b of the second gripper's wire frame in the base wire frame (translation m,
/// a proper rotation). The planner uses it for the gripper poses of its states (planning in the
/// F/T space with learned models; planning::with_pose_map).
///
/// Only built with LibTorch (FTWIRE_HAVE_LEARNING, the ftwire_learning target).
#include <memory>
#include <mutex>
#include <string>

#include "ftwire/geometry/types.hpp"
#include "ftwire/learning/model.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::learning {

/// A loaded lambda model file, callable from several worker threads (calls are serialised).
class PoseModel {
 public:
  /// Loads `path`; nullptr and a one-line `error` (naming the file) for a missing or bad file, a
  /// model of another kind than lambda, or metadata without valid wire parameters.
  static std::unique_ptr<PoseModel> load(const std::string& path, std::string& error);

  /// "lambda <path>", for logs and messages.
  [[nodiscard]] std::string name() const { return "lambda " + path_; }
  /// The wire the model was trained on (metadata "wire"): c N·m², L m, radius m.
  [[nodiscard]] const rod::WireParams& wire() const { return wire_; }

  /// b for a (SI, base wire frame). false and a one-line `error` on non-finite input or a
  /// degenerate network output.
  bool pose(const geometry::Vec6& a, geometry::Pose& b, std::string& error) const;

 private:
  PoseModel() = default;
  std::unique_ptr<Model> model_;
  std::string path_;
  rod::WireParams wire_;
  mutable std::mutex mutex_;  // one LibTorch call at a time
};

}  // namespace ftwire::learning
