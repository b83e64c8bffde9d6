// WireModel backed by the analytic Kirchhoff model (ftwire::rod). Built only with ftwire::rod.
#include <cmath>
#include <stdexcept>

#include "ftwire/planning/model.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shape_fit.hpp"

namespace ftwire::planning {
namespace {

class RodModel final : public WireModel {
 public:
  RodModel(const rod::WireParams& p, int points, const Vec3& load) : p_(p) {
    if (auto err = p.validate()) throw std::invalid_argument("rod model: " + *err);
    if (points < 2) throw std::invalid_argument("rod model: points must be >= 2");
    if (!load.allFinite()) throw std::invalid_argument("rod model: the load must be finite (N/m)");
    opt_.points = points;
    opt_.jacobian = true;
    opt_.stability = true;
    opt_.self_intersection = true;
    opt_.load = load;
  }

  [[nodiscard]] ModelSample evaluate(const Vec6& a) const override {
    ModelSample s;
    if (opt_.load == Vec3::Zero() && rod::is_singular(p_, a)) {  // cheap: forward() need not run there
      s.ok = true;
      s.singular = true;
      return s;
    }
    rod::ForwardResult f = rod::forward(p_, a, opt_);
    s.ok = f.ok;
    s.error = f.error;
    s.points = std::move(f.points);
    s.tip = f.tip;
    s.singular = f.singular;
    s.stable = f.stable;
    s.self_intersecting = f.self_intersecting;
    return s;
  }
  [[nodiscard]] Vec6 normalise(const Vec6& a) const override { return rod::normalise(p_, a); }
  [[nodiscard]] Vec6 denormalise(const Vec6& a_hat) const override { return rod::denormalise(p_, a_hat); }
  [[nodiscard]] ShapeFitOutcome fit_shape(const std::vector<Vec3>& points,
                                          const std::optional<Vec6>& seed) const override {
    ShapeFitOutcome out;
#ifdef FTWIRE_ROD_HAS_SHAPE_FIT
    rod::FitOptions fo;
    fo.ordered = true;
    fo.seed = seed;
    const rod::FitResult r = rod::fit_shape(p_, points, fo);
    out.ok = r.ok;
    out.error = r.error;
    out.a = r.a;
    out.rms = r.rms;
#else
    (void)points;
    (void)seed;
    out.error = "shape fit not available: ftwire::rod is built without shape_fit";
#endif
    return out;
  }
  [[nodiscard]] const rod::WireParams& params() const override { return p_; }

 private:
  rod::WireParams p_;
  rod::ForwardOptions opt_;
};

}  // namespace

std::shared_ptr<WireModel> make_rod_model(const rod::WireParams& params, int points) {
  return std::make_shared<RodModel>(params, points, Vec3::Zero());
}

std::shared_ptr<WireModel> make_loaded_rod_model(const rod::WireParams& params, double line_density_kg_m,
                                                 const Vec3& gravity_base, int points) {
  if (!(std::isfinite(line_density_kg_m) && line_density_kg_m >= 0.0))
    throw std::invalid_argument("loaded model: line density must be >= 0 (kg/m)");
  if (!gravity_base.allFinite()) throw std::invalid_argument("loaded model: gravity must be finite (m/s²)");
  return std::make_shared<RodModel>(params, points, rod::weight(line_density_kg_m, gravity_base));
}

}  // namespace ftwire::planning
