#pragma once
/// @file Shooting: find a with q(L; a) = b by damped Newton on J(L) with a line search.
#include <string>

#include "ftwire/rod/forward.hpp"

namespace ftwire::rod {

struct ShootOptions {
  int max_iterations = 50;
  double tolerance = 1e-10;  ///< on ‖log(b⁻¹ q(L))‖ with translation divided by L
  ForwardOptions forward{};  ///< used for the Newton iterations (points/stability ignored)
};

struct ShootResult {
  bool converged = false;
  std::string error;
  Vec6 a = Vec6::Zero();
  double residual = 0.0;  ///< final ‖log(b⁻¹ q(L))‖ (rotation rad, translation/L)
  int iterations = 0;
  bool stable = false;  ///< stability of the solution
};

ShootResult shoot(const WireParams& p, const Pose& b, const Vec6& seed, const ShootOptions& opt = {});

}  // namespace ftwire::rod
