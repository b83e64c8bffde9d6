#include "ftwire/planning/motion_validator.hpp"

#include <ompl/base/SpaceInformation.h>

#include <queue>

namespace ftwire::planning {

namespace ob = ompl::base;

WireMotionValidator::WireMotionValidator(const ob::SpaceInformationPtr& si) : ob::MotionValidator(si) {}

bool WireMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const auto& space = si_->getStateSpace();
  const unsigned n = space->validSegmentCount(s1, s2);
  if (!si_->isValid(s2)) {
    ++invalid_;
    return false;
  }
  if (n < 2) {
    ++valid_;
    return true;
  }
  // Bisection order over the interior points i/n, i = 1..n−1.
  ob::State* tmp = si_->allocState();
  std::queue<std::pair<unsigned, unsigned>> q;
  q.emplace(1, n - 1);
  bool ok = true;
  while (ok && !q.empty()) {
    const auto [lo, hi] = q.front();
    q.pop();
    const unsigned mid = (lo + hi) / 2;
    space->interpolate(s1, s2, static_cast<double>(mid) / n, tmp);
    if (!si_->isValid(tmp)) {
      ok = false;
      break;
    }
    if (lo < mid) q.emplace(lo, mid - 1);
    if (mid < hi) q.emplace(mid + 1, hi);
  }
  si_->freeState(tmp);
  ok ? ++valid_ : ++invalid_;
  return ok;
}

bool WireMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& last_valid) const {
  // In order from s1, so that last_valid is the last valid state before the first invalid one.
  const auto& space = si_->getStateSpace();
  const unsigned n = space->validSegmentCount(s1, s2);
  ob::State* tmp = si_->allocState();
  for (unsigned i = 1; i <= n; ++i) {
    space->interpolate(s1, s2, static_cast<double>(i) / n, tmp);
    if (!si_->isValid(tmp)) {
      last_valid.second = static_cast<double>(i - 1) / n;
      if (last_valid.first != nullptr) space->interpolate(s1, s2, last_valid.second, last_valid.first);
      si_->freeState(tmp);
      ++invalid_;
      return false;
    }
  }
  si_->freeState(tmp);
  ++valid_;
  return true;
}

}  // namespace ftwire::planning
