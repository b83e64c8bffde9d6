#include "ftwire/sim/wire_from_params.hpp"

namespace ftwire::sim {

Wire wire_from_params(const rod::WireParams& p, double line_density_kg_m) {
  Wire w;
  w.c = p.c;
  w.L = p.L;
  w.rho_a = line_density_kg_m;
  w.u_rest = p.u_rest;
  w.radius = (p.radius > 0.0 && p.radius < 0.1 * p.L) ? p.radius : 0.01 * p.L;
  return w;
}

}  // namespace ftwire::sim
