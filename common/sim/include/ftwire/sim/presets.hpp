#pragma once
/// @file Wire presets of DESIGN.md §5 (stiffness, lengths, weight, rest curvature).
///
/// | name | d | c (N·m²) | L (m) | ρA (kg/m) | rest curvature (1/m) |
/// |---|---|---|---|---|---|
/// | nitinol-2mm-630 / -820 | 2 mm | (0.042, 0.055, 0.055) | 0.63 / 0.82 | 6450·π·0.001² = 0.02026 | 0 |
/// | nitinol-3mm-820 / -910 | 3 mm | (0.214, 0.278, 0.278) | 0.82 / 0.91 | 6450·π·0.0015² = 0.04559 | 0 |
/// | cable-3mm-500 / -920 | 3 mm | (9.0e-4, 1.2e-3, 1.2e-3) | 0.50 / 0.92 | 0.0180 | (0, 0, 2.5) |
///
/// Nitinol: c2 = E·π·d⁴/64 with E ≈ 70 GPa (austenitic NiTi), c1 = G·J with G/E ≈ 0.38 (the
/// measured values of DESIGN.md). Density 6450 kg/m³.
/// Electrical cable (3 mm PVC-insulated stranded copper, e.g. a 2-core 0.25 mm² flex): bending
/// stiffness of such cables is measured at 0.5–2·10⁻³ N·m² (strands slide, far below a solid
/// rod's), torsion somewhat lower; mass 18 g/m (copper ~30 % of the section at 8960 kg/m³ plus
/// PVC at 1400 kg/m³, effective 2550 kg/m³). It comes off a spool, so it keeps a rest curvature
/// of 2.5 1/m (radius 0.4 m) about body z. Gravity numbers 18 and 114: weight dominates.
#include <string>
#include <vector>

#include "ftwire/sim/wire.hpp"

namespace ftwire::sim {

/// Nitinol density, kg/m³.
inline constexpr double kNitinolDensity = 6450.0;

struct WirePreset {
  std::string name;         ///< e.g. "nitinol-2mm-820"
  std::string description;  ///< one line
  Wire wire;
};

/// All presets, in the order of the table above.
const std::vector<WirePreset>& wire_presets();

/// Preset by name; throws std::invalid_argument listing the known names if unknown.
Wire preset(const std::string& name);

}  // namespace ftwire::sim
