#include "ftwire/sim/presets.hpp"

#include <stdexcept>

namespace ftwire::sim {
namespace {

Wire make(const Vec3& c, double L, double rho_a, double diameter, const Vec3& u_rest = Vec3::Zero()) {
  Wire w;
  w.c = c;
  w.L = L;
  w.rho_a = rho_a;
  w.radius = diameter / 2.0;
  w.u_rest = u_rest;
  return w;
}

}  // namespace

const std::vector<WirePreset>& wire_presets() {
  static const std::vector<WirePreset> presets = [] {
    const Vec3 c2mm{0.042, 0.055, 0.055};
    const Vec3 c3mm{0.214, 0.278, 0.278};
    const Vec3 ccable{9.0e-4, 1.2e-3, 1.2e-3};
    const double rho2 = linear_density(kNitinolDensity, 0.002);
    const double rho3 = linear_density(kNitinolDensity, 0.003);
    const double rho_cable = 0.018;
    const Vec3 curl{0.0, 0.0, 2.5};
    return std::vector<WirePreset>{
        {"nitinol-2mm-630", "superelastic Nitinol, 2 mm, 0.63 m", make(c2mm, 0.63, rho2, 0.002)},
        {"nitinol-2mm-820", "superelastic Nitinol, 2 mm, 0.82 m (shared/data/nitinol-2mm-820)",
         make(c2mm, 0.82, rho2, 0.002)},
        {"nitinol-3mm-820", "superelastic Nitinol, 3 mm, 0.82 m", make(c3mm, 0.82, rho3, 0.003)},
        {"nitinol-3mm-910", "superelastic Nitinol, 3 mm, 0.91 m", make(c3mm, 0.91, rho3, 0.003)},
        {"cable-3mm-500", "soft pre-curved electrical cable, 3 mm, 0.50 m",
         make(ccable, 0.50, rho_cable, 0.003, curl)},
        {"cable-3mm-920", "soft pre-curved electrical cable, 3 mm, 0.92 m",
         make(ccable, 0.92, rho_cable, 0.003, curl)},
    };
  }();
  return presets;
}

Wire preset(const std::string& name) {
  std::string known;
  for (const auto& p : wire_presets()) {
    if (p.name == name) return p.wire;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument("unknown wire preset '" + name + "' (known: " + known + ")");
}

}  // namespace ftwire::sim
