#pragma once
/// @file Start/goal pairs of the experiments over the real system (control, faults): around the
/// simulator's default start pose, drawn with the true parameters (control::random_pairs).
#include <cstdint>
#include <vector>

#include "ftwire/control/experiment_pairs.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::cli::system {

/// n pairs around the simulator's default start pose (p = (0.6, 0.1, 0)·L, R = Rz(−0.6)):
/// starts within ±0.1 m / ±0.4 rad per axis of it, goals within ±0.05 m / ±0.25 rad of the
/// start (as the demo's goals), gravity-free, their straight line in A stable. Wire states in
/// N·m, N (base wire frame). Throws Abort when the reference pose has no equilibrium.
std::vector<control::ExperimentPair> make_pairs(const sim::Wire& w, int n, std::uint64_t seed);

}  // namespace ftwire::cli::system
