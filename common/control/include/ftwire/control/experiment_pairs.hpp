#pragma once
/// @file Random start/goal pairs for the control experiment (thesis §4.1.4, Table 4.3): pairs of
/// stable wire states whose straight line in A is stable all along (the closed loop follows that
/// line to first order and the open-loop baseline executes it), drawn as random gripper
/// displacements around a reference pose and solved with rod::shoot.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/control/config.hpp"

namespace ftwire::control {

struct PairOptions {
  double start_rotation = 0.4;      ///< rad: start pose = b_ref·exp(ξ), |ω_i| ≤ this per axis
  double start_translation = 0.10;  ///< m: |v_i| ≤ this per axis
  double goal_rotation = 0.25;      ///< rad: goal pose = b_start·exp(ξ), per axis
  double goal_translation = 0.05;   ///< m, per axis
  double min_distance = 0.3;        ///< ‖a_g − a_s‖ lower bound, normalised A metric
  double max_reach = 0.9;           ///< ‖translation of b‖ ≤ max_reach·L for starts and goals
  int line_checks = 10;             ///< states checked on each straight line (ends included: +1)
  int max_attempts_per_pair = 200;
};

struct ExperimentPair {
  Vec6 start = Vec6::Zero();        ///< N·m, N (base wire frame)
  Vec6 goal = Vec6::Zero();         ///< N·m, N
  Pose b_start = Pose::Identity();  ///< model pose Γ(start), base wire frame, m
  Pose b_goal = Pose::Identity();   ///< model pose Γ(goal)
  double distance = 0.0;            ///< ‖goal − start‖, normalised A metric
};

/// True when every one of the n + 1 equally spaced states of the straight line a → b (ends
/// included) is stable and not singular under the model p (rod::forward's det J sign test).
bool straight_line_stable(const rod::WireParams& p, const Vec6& a, const Vec6& b, int n = 10);

/// `n` pairs drawn with a std::mt19937_64 seeded by `seed` around the reference pose `b_ref`
/// (whose wire state is `a_ref`, the seed of the first shot). Each pair's start and goal are
/// stable equilibria of p, their straight line is stable, and so is the line from the previous
/// pair's goal (or a_ref) to its start — the sequence can be run back to back. Returns nothing
/// with `error` set when fewer than n pairs were found within the attempt budget.
std::optional<std::vector<ExperimentPair>> random_pairs(const rod::WireParams& p, const Pose& b_ref,
                                                        const Vec6& a_ref, int n, std::uint64_t seed,
                                                        const PairOptions& o = {},
                                                        std::string* error = nullptr);

}  // namespace ftwire::control
