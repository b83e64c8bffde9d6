#pragma once
/// @file A simulated plant for in-process closed loops (tests, demo, experiment): the arm moves
/// the second gripper to b, the wire settles to its equilibrium, the sensor reads a.
#include <cstdint>
#include <random>
#include <string>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

struct PlantMove {
  bool ok = false;       ///< false: the command could not be executed (error says why)
  bool snapped = false;  ///< the wire's equilibrium at the new pose is unstable (it would snap)
  std::string error;
};

class Plant {
 public:
  virtual ~Plant() = default;
  /// Current pose b of the second gripper's wire frame in the base wire frame.
  [[nodiscard]] virtual Pose pose() const = 0;
  /// One wire-state reading a (N·m, N, base wire frame); a noisy plant returns a new draw each call.
  virtual Vec6 sample() = 0;
  /// Moves the second gripper to `target` (base wire frame) and lets the wire settle.
  virtual PlantMove move_to(const Pose& target) = 0;
};

/// Positioning noise of the arm: the executed pose is target·exp(bias)·exp((ω, v)), ω ~ N(0, σ_r² I),
/// v ~ N(0, σ_t² I) (the reference experiments: σ_t = 10 mm, σ_r = 3°).
struct ArmNoise {
  double translation_sigma = 0.0;  ///< m
  double rotation_sigma = 0.0;     ///< rad
  /// Constant positioning error (ω rad, v m; body twist): executed = target·exp(bias)·exp(noise),
  /// e.g. a calibration error between the two arms, the same on every command.
  Vec6 bias = Vec6::Zero();
  std::uint64_t seed = 1;
};

/// The exact-model plant: the wire obeys rod::forward with parameters `truth` (which may differ
/// from the controller's model: a perturbed plant). move_to() shoots for the executed pose from
/// the previous equilibrium (quasi-static continuation), so a small step follows the branch; a
/// large one that does not converge is followed in geodesic sub-steps (1, 2, 4, … 64), as the
/// arm's continuous motion would carry the wire.
class ExactModelPlant : public Plant {
 public:
  /// Starts at wire state a0 (N·m, N) and pose Γ_truth(a0). Throws std::invalid_argument if
  /// `truth` is invalid or the forward model fails at a0.
  ExactModelPlant(rod::WireParams truth, const Vec6& a0, ArmNoise noise = {});

  [[nodiscard]] Pose pose() const override { return b_; }
  Vec6 sample() override { return a_; }
  PlantMove move_to(const Pose& target) override;

  /// True wire state (N·m, N) and whether its equilibrium is stable.
  [[nodiscard]] const Vec6& wire_state() const { return a_; }
  [[nodiscard]] bool stable() const { return stable_; }
  [[nodiscard]] const rod::WireParams& truth() const { return truth_; }
  [[nodiscard]] int moves() const { return moves_; }

 private:
  rod::WireParams truth_;
  ArmNoise noise_;
  std::mt19937_64 rng_;
  Vec6 a_;
  Pose b_;
  bool stable_ = true;
  int moves_ = 0;
};

}  // namespace ftwire::control
