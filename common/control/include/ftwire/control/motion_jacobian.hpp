#pragma once
/// @file J(a) along the arm's motion, for predicting the wrench change a gripper motion causes
/// (δa = J⁻¹·δb, the collision detector's motion prediction, sensing/motion_alignment.hpp).
///
/// Why at the model's equilibrium for the measured pose b, not at the measured wrench: J is
/// steep in a: in a development run of collision_study on the 3 mm Nitinol wire (0.82 m, gravity
/// on, uncalibrated sensor), a bias of 0.6 N in f1 (of 17 N) turned J⁻¹·δb around in three of six
/// axes, while J at the equilibrium for b followed the true change. motion_jacobian_test checks
/// that J from a biased seed is the J of the equilibrium and that J⁻¹·δb is right to second
/// order. The gripper pose comes from the arm's kinematics (or motion capture) and is far better
/// known than the wrench. The first equilibrium of a motion is seeded with the measured wrench
/// (it picks the branch the wire is on), later ones with the previous equilibrium (warm start).
#include <optional>
#include <string>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

class MotionJacobian {
 public:
  /// `load` inactive: the weightless rod. Throws std::invalid_argument on invalid p or load.
  MotionJacobian(const rod::WireParams& p, const Loading& load);

  /// J(a*) with a* the model's equilibrium at b (second gripper's wire frame in the base wire
  /// frame, m) near the previous a* or, after reset(), near `measured` (N·m, N; base wire frame).
  /// Nothing, and `error` set, if the equilibrium does not converge, lands more than
  /// max_seed_distance (normalised A metric) from a fresh seed (another branch), or J is
  /// singular; the next call then starts from `measured` again.
  std::optional<Mat6> at(const Pose& b, const Vec6& measured, std::string* error = nullptr);
  /// Forgets the warm start (e.g. while the arm is still).
  void reset() { equilibrium_.reset(); }
  /// The last equilibrium a*, N·m and N (base wire frame), if the last call succeeded.
  [[nodiscard]] const std::optional<Vec6>& equilibrium() const { return equilibrium_; }

  /// Largest normalised distance between a fresh seed and its equilibrium.
  double max_seed_distance = 5.0;

 private:
  rod::WireParams params_;
  Loading load_;
  std::optional<Vec6> equilibrium_;
};

}  // namespace ftwire::control
