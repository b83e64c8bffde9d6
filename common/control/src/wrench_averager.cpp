#include "ftwire/control/wrench_averager.hpp"

#include <algorithm>

namespace ftwire::control {

WrenchAverager::WrenchAverager(int n) : n_(std::max(1, n)) {}

bool WrenchAverager::add(const Vec6& a) {
  if (!a.allFinite()) return false;
  if (count_ < n_) {
    sum_ += a;
    ++count_;
  }
  return true;
}

void WrenchAverager::reset() {
  count_ = 0;
  sum_.setZero();
}

std::optional<Vec6> WrenchAverager::mean() const {
  if (count_ < n_) return std::nullopt;
  return Vec6(sum_ / static_cast<double>(count_));
}

}  // namespace ftwire::control
