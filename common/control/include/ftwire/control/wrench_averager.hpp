#pragma once
/// @file Mean of the last n valid wire-state samples ã (N·m, N): the controller's feedback.
#include <cstddef>
#include <optional>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

class WrenchAverager {
 public:
  /// Averages `n` ≥ 1 samples.
  explicit WrenchAverager(int n = 1);
  /// Adds a sample; a non-finite one is refused (false) and not counted.
  bool add(const Vec6& a);
  void reset();
  [[nodiscard]] int count() const { return count_; }
  [[nodiscard]] int target() const { return n_; }
  [[nodiscard]] bool ready() const { return count_ >= n_; }
  /// Mean of the first n samples added since reset() (later ones are ignored: the feedback of
  /// one step is the n samples right after the arm settled), or nothing before n arrived.
  [[nodiscard]] std::optional<Vec6> mean() const;

 private:
  int n_;
  int count_ = 0;
  Vec6 sum_ = Vec6::Zero();
};

}  // namespace ftwire::control
