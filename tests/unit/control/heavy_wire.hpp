#pragma once
/// The heavy wire of the control tests: Nitinol 3 mm, 0.82 m (ρA ≈ 0.0455 kg/m), gravity along −z
/// of the base wire frame.
#include "ftwire/control/config.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::control::test {

struct HeavyWire {
  rod::WireParams p;
  Loading load;
  HeavyWire() {
    const sim::Wire w = sim::preset("nitinol-3mm-820");
    p.c = w.c;
    p.L = w.L;
    p.radius = w.radius;
    load.line_density_kg_m = w.rho_a;
    load.gravity_base = Vec3(0.0, 0.0, -sim::kStandardGravity);
  }
  /// The wrench (N·m, N) of normalised â.
  [[nodiscard]] Vec6 a(const Vec6& a_hat) const { return rod::denormalise(p, a_hat); }
  [[nodiscard]] Vec6 a(double t1, double t2, double t3, double f1, double f2, double f3) const {
    return a((Vec6() << t1, t2, t3, f1, f2, f3).finished());
  }
};

}  // namespace ftwire::control::test
