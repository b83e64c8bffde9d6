#pragma once
/// @file The simulator's wire for a model's parameters: the one place that turns the rod
/// library's η = (c, L, û, radius) plus a line density into a sim::Wire, so every gravity-loaded
/// model (identification, shape estimation, calibration, planning, control) integrates the same rod.
#include "ftwire/rod/wire_params.hpp"
#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

/// c (N·m²), L (m), û (1/m) from `p`, ρA = `line_density_kg_m` (kg/m). The radius is p.radius
/// when it is a plausible cross-section (0 < r < L/10), else L/100: integrate_rod does not use it
/// (collision only), it only has to pass Wire::validate(). Not validated here.
Wire wire_from_params(const rod::WireParams& p, double line_density_kg_m);

}  // namespace ftwire::sim
