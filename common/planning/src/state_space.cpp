#include "ftwire/planning/state_space.hpp"

namespace ftwire::planning {

namespace ob = ompl::base;

WireStateSpace::WireStateSpace(std::shared_ptr<const WireModel> model, const PlannerConfig& config)
    : ob::RealVectorStateSpace(6), model_(std::move(model)), resolution_(config.motion_resolution) {
  setName("WireA");
  static const char* names[6] = {"tau1_hat", "tau2_hat", "tau3_hat", "f1_hat", "f2_hat", "f3_hat"};
  ob::RealVectorBounds b(6);
  for (int i = 0; i < 6; ++i) {
    b.setLow(static_cast<unsigned>(i), -config.bound_hat(i));
    b.setHigh(static_cast<unsigned>(i), config.bound_hat(i));
    setDimensionName(static_cast<unsigned>(i), names[i]);
  }
  setBounds(b);
  // validSegmentCount(s1, s2) = ceil(d / (fraction · maxExtent)) = ceil(d / resolution).
  setLongestValidSegmentFraction(resolution_ / getMaximumExtent());
}

Vec6 WireStateSpace::coords(const ob::State* s) {
  const auto* v = s->as<StateType>()->values;
  Vec6 x;
  for (int i = 0; i < 6; ++i) x(i) = v[i];
  return x;
}

Vec6 WireStateSpace::wrench(const ob::State* s) const { return model_->denormalise(coords(s)); }

void WireStateSpace::set_wrench(ob::State* s, const Vec6& a) const {
  const Vec6 x = model_->normalise(a);
  auto* v = s->as<StateType>()->values;
  for (int i = 0; i < 6; ++i) v[i] = x(i);
}

}  // namespace ftwire::planning
