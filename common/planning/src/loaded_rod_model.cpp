// WireModel backed by the gravity-loaded rod of ftwire::sim (the simulator's own wire model).
// Built only with ftwire::sim.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftwire/planning/model.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/self_intersection.hpp"
#include "ftwire/rod/stability.hpp"
#include "ftwire/sim/loaded_rod.hpp"
#include "ftwire/sim/wire_from_params.hpp"

namespace ftwire::planning {
namespace {

class LoadedRodModel final : public WireModel {
 public:
  LoadedRodModel(const rod::WireParams& p, double rho_a, const Vec3& gravity_base, int points)
      : gravity_free_(make_rod_model(p, points)), p_(p), gravity_base_(gravity_base), points_(points) {
    if (!(std::isfinite(rho_a) && rho_a >= 0.0))
      throw std::invalid_argument("loaded model: line density must be >= 0 (kg/m)");
    if (!gravity_base.allFinite()) throw std::invalid_argument("loaded model: gravity must be finite (m/s²)");
    if (points < 2) throw std::invalid_argument("loaded model: points must be >= 2");
    wire_ = sim::wire_from_params(p, rho_a);
    if (auto e = wire_.validate()) throw std::invalid_argument("loaded model: " + *e);
    weightless_ = rho_a == 0.0 || gravity_base.squaredNorm() == 0.0;
  }

  [[nodiscard]] ModelSample evaluate(const Vec6& a) const override {
    if (weightless_) return gravity_free_->evaluate(a);
    ModelSample s;
    sim::RodOptions o;
    // Fine enough for collision checks: the RK4 rule of common/rod (24 steps per unit of λ′).
    o.steps = std::max(o.steps, rod::default_steps_rk4(p_, a));
    o.points = points_;
    o.stability = true;
    sim::RodResult r = sim::integrate_rod(wire_, gravity_base_, a, o);
    if (!r.ok || !r.tip.matrix().allFinite()) {
      s.error = r.ok ? "loaded rod integration diverged (non-finite tip)" : r.error;
      return s;
    }
    s.ok = true;
    s.tip = r.tip;
    s.stable = r.stability.stable;
    // Gravity breaks the straight singular set of the weightless rod: nothing is singular here.
    s.singular = false;
    const double ds = p_.L / static_cast<double>(points_ - 1);
    s.self_intersecting = p_.radius > 0.0 && rod::self_intersecting(r.points, ds, 2.0 * p_.radius,
                                                                    M_PI * 2.0 * p_.radius + 2.0 * ds);
    s.points = std::move(r.points);
    return s;
  }
  [[nodiscard]] Vec6 normalise(const Vec6& a) const override { return rod::normalise(p_, a); }
  [[nodiscard]] Vec6 denormalise(const Vec6& a_hat) const override { return rod::denormalise(p_, a_hat); }
  [[nodiscard]] ShapeFitOutcome fit_shape(const std::vector<Vec3>& points,
                                          const std::optional<Vec6>& seed) const override {
    return gravity_free_->fit_shape(points, seed);
  }
  [[nodiscard]] const rod::WireParams& params() const override { return p_; }

 private:
  std::shared_ptr<WireModel> gravity_free_;
  rod::WireParams p_;
  sim::Wire wire_;
  Vec3 gravity_base_;
  int points_;
  bool weightless_ = false;
};

}  // namespace

std::shared_ptr<WireModel> make_loaded_rod_model(const rod::WireParams& params, double line_density_kg_m,
                                                 const Vec3& gravity_base, int points) {
  return std::make_shared<LoadedRodModel>(params, line_density_kg_m, gravity_base, points);
}

}  // namespace ftwire::planning
