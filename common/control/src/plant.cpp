#include "ftwire/control/plant.hpp"

#include <stdexcept>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::control {

ExactModelPlant::ExactModelPlant(rod::WireParams truth, const Vec6& a0, ArmNoise noise)
    : truth_(std::move(truth)), noise_(noise), rng_(noise.seed), a_(a0) {
  if (auto e = truth_.validate()) throw std::invalid_argument("plant wire parameters: " + *e);
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.self_intersection = false;
  const rod::ForwardResult fr = rod::forward(truth_, a0, fo);
  if (!fr.ok) throw std::invalid_argument("plant start state: " + fr.error);
  b_ = fr.tip;
  stable_ = fr.stable;
}

PlantMove ExactModelPlant::move_to(const Pose& target) {
  PlantMove m;
  if (!target.matrix().allFinite()) {
    m.error = "target pose is not finite";
    return m;
  }
  Pose executed = target * geometry::exp_se3(noise_.bias);
  if (noise_.translation_sigma > 0.0 || noise_.rotation_sigma > 0.0) {
    std::normal_distribution<double> n01(0.0, 1.0);
    Vec6 xi;
    for (int i = 0; i < 3; ++i) xi(i) = noise_.rotation_sigma * n01(rng_);
    for (int i = 3; i < 6; ++i) xi(i) = noise_.translation_sigma * n01(rng_);
    executed = executed * geometry::exp_se3(xi);
  }
  // The arm moves continuously: follow the equilibrium along the geodesic b → executed, in
  // 1, 2, 4, … 64 sub-steps until every shot converges (quasi-static continuation).
  const Vec6 xi = geometry::log_se3(b_.inverse() * executed);
  rod::ShootResult sr;
  for (int n = 1; n <= 64; n *= 2) {
    Vec6 a = a_;
    bool ok = true;
    for (int k = 1; k <= n && ok; ++k) {
      const Pose bk = k == n ? executed : b_ * geometry::exp_se3(xi * (static_cast<double>(k) / n));
      sr = rod::shoot(truth_, bk, a);
      ok = sr.converged;
      a = sr.a;
    }
    if (ok) break;
  }
  if (!sr.converged) {
    m.error = "no equilibrium found at the commanded pose: " + sr.error;
    return m;
  }
  a_ = sr.a;
  b_ = executed;
  stable_ = sr.stable;
  ++moves_;
  m.ok = true;
  m.snapped = !sr.stable;
  return m;
}

}  // namespace ftwire::control
