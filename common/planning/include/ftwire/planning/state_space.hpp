#pragma once
/// @file 6-D OMPL state space over A in normalised coordinates.
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "ftwire/planning/config.hpp"

namespace ftwire::planning {

/// RealVectorStateSpace over â = normalise(a) (rod/metric.hpp), bounds ±config.bound_hat. The
/// Euclidean distance of this space is the normalised A-space metric (rod::distance). Its longest
/// valid segment is config.motion_resolution, so OMPL's interpolation and validSegmentCount agree
/// with WireMotionValidator.
class WireStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  WireStateSpace(std::shared_ptr<const WireModel> model, const PlannerConfig& config);

  /// a (SI) of a state.
  [[nodiscard]] Vec6 wrench(const ompl::base::State* s) const;
  /// Writes normalise(a) into s.
  void set_wrench(ompl::base::State* s, const Vec6& a) const;
  /// Normalised coordinates of a state.
  [[nodiscard]] static Vec6 coords(const ompl::base::State* s);

  [[nodiscard]] const WireModel& model() const { return *model_; }
  [[nodiscard]] double resolution() const { return resolution_; }

 private:
  std::shared_ptr<const WireModel> model_;
  double resolution_;
};

}  // namespace ftwire::planning
