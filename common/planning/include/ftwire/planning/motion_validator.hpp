#pragma once
/// @file Discrete motion validation at a documented resolution in the normalised metric.
#include <ompl/base/MotionValidator.h>

#include "ftwire/planning/validity.hpp"

namespace ftwire::planning {

/// An edge s1 → s2 (straight in normalised A-space) is valid if the states at fractions i/n,
/// i = 1..n, n = ceil(‖ŝ2 − ŝ1‖ / resolution) (WireStateSpace::validSegmentCount), are all valid;
/// s1 is assumed valid (OMPL's contract). States are visited in bisection order so a blocked edge
/// fails early. Consecutive checked states are at most `resolution` apart: an unstable or
/// colliding region thinner than that along the edge can be missed (see README).
class WireMotionValidator : public ompl::base::MotionValidator {
 public:
  explicit WireMotionValidator(const ompl::base::SpaceInformationPtr& si);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;
};

}  // namespace ftwire::planning
