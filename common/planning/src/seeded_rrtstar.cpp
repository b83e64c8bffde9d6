#include "seeded_rrtstar.hpp"

#include <ompl/base/Goal.h>

namespace ftwire::planning::detail {

bool SeededRRTstar::seed(const ompl::geometric::PathGeometric& path) {
  checkValidity();  // runs setup() if needed: nn_ and opt_ exist afterwards
  if (path.getStateCount() < 2 || !nn_ || nn_->size() != 0) return false;
  ompl::base::Goal* goal = pdef_->getGoal().get();
  if (!goal->isSatisfied(path.getState(path.getStateCount() - 1))) return false;
  const ompl::base::State* st = pis_.nextStart();
  if (st == nullptr || si_->distance(st, path.getState(0)) > 1e-12) return false;
  auto* prev = new Motion(si_);
  si_->copyState(prev->state, st);
  prev->cost = opt_->identityCost();
  nn_->add(prev);
  startMotions_.push_back(prev);
  for (std::size_t k = 1; k < path.getStateCount(); ++k) {
    auto* m = new Motion(si_);
    si_->copyState(m->state, path.getState(k));
    m->parent = prev;
    m->incCost = opt_->motionCost(prev->state, m->state);
    m->cost = opt_->combineCosts(prev->cost, m->incCost);
    prev->children.push_back(m);
    nn_->add(m);
    prev = m;
  }
  prev->inGoal = true;
  goalMotions_.push_back(prev);
  bestGoalMotion_ = prev;
  bestCost_ = prev->cost;
  return true;
}

}  // namespace ftwire::planning::detail
