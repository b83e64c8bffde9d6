#include "system/pairs.hpp"

#include <string>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "system/system.hpp"

namespace ftwire::cli::system {

std::vector<control::ExperimentPair> make_pairs(const sim::Wire& w, int n, std::uint64_t seed) {
  rod::WireParams p;
  p.c = w.c;
  p.L = w.L;
  geometry::Pose b_ref = geometry::Pose::Identity();
  b_ref.linear() = Eigen::AngleAxisd(-0.6, geometry::Vec3::UnitZ()).toRotationMatrix();
  b_ref.translation() = geometry::Vec3(0.6, 0.1, 0.0) * w.L;
  const auto eq = sim::solve_gravity_free(w, b_ref);
  if (!eq.converged) throw Abort("no gravity-free equilibrium at the reference pose: " + eq.error);
  std::string error;
  auto pairs = control::random_pairs(p, b_ref, eq.a, n, seed, control::PairOptions{}, &error);
  if (!pairs) throw Abort(error);
  return *pairs;
}

}  // namespace ftwire::cli::system
