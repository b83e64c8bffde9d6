/// Gravity-aware model wrench (sensing/loaded_model_wrench.hpp): on markers sampled from the
/// gravity-loaded rod it recovers the base wrench, where the gravity-free fit cannot.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sensing/loaded_model_wrench.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/wire.hpp"

namespace {
namespace sensing = ftwire::sensing;
namespace sim = ftwire::sim;
namespace rod = ftwire::rod;
using ftwire::geometry::Vec3;
using ftwire::geometry::Vec6;

struct Case {
  rod::WireParams params;
  double rho_a = 0.0;
  Vec3 g = Vec3::Zero();
  Vec6 a = Vec6::Zero();
  std::vector<Vec3> markers;
};

/// nitinol-2mm-820 (gravity number ≈ 1: the weight matters), base tangent horizontal, markers
/// at t = j·L/10 (j = 1..10) on the loaded centreline: nodes of the fit's own 81-point polyline,
/// so the true a has zero residual up to the step-count difference.
Case make_case(const Vec6& a_hat, const Vec3& g) {
  Case c;
  const sim::Wire w = sim::preset("nitinol-2mm-820");
  c.params.c = w.c;
  c.params.L = w.L;
  c.params.radius = w.radius;
  c.rho_a = w.rho_a;
  c.g = g;
  c.a = rod::denormalise(c.params, a_hat);
  rod::ForwardOptions ro = w.model_options(g, 400);
  ro.points = 81;
  const rod::ForwardResult r = rod::forward(w.params(), c.a, ro);
  EXPECT_TRUE(r.ok) << r.error;
  for (int j = 1; j <= 10; ++j) c.markers.push_back(r.points.at(static_cast<std::size_t>(8 * j)));
  return c;
}

const Vec3 kGravityDown{0.0, 0.0, -sim::kStandardGravity};

TEST(LoadedModelWrench, RecoversTheWrenchOfTheLoadedRodWhereTheGravityFreeFitCannot) {
  const Vec6 a_hat = (Vec6() << 0.1, 0.5, -1.0, 0.5, 1.0, 2.0).finished();
  for (const bool ordered : {false, true}) {
    SCOPED_TRACE(ordered ? "ordered" : "unordered");
    const Case c = make_case(a_hat, kGravityDown);
    sensing::LoadedFitOptions o;
    o.ordered = ordered;
    const auto r = sensing::fit_loaded_shape(c.params, c.rho_a, c.g, c.markers, std::nullopt, o);
    ASSERT_TRUE(r.ok) << r.error;
    // The seed (gravity-free fit) is visibly biased by the weight: mm of misfit, a far off.
    const double d_seed = rod::distance(c.params, r.seed_a, c.a);
    EXPECT_GT(r.gravity_free_rms, 2e-5);
    EXPECT_GT(d_seed, 0.1);
    // The loaded fit: markers reproduced to the RK4 discretisation (µm), a to 1e-4 in â.
    EXPECT_LT(r.rms, 2e-6);
    EXPECT_LT(rod::distance(c.params, r.a, c.a), 1e-4);
    EXPECT_LT(rod::distance(c.params, r.a, c.a), 1e-3 * d_seed);
  }
}

TEST(LoadedModelWrench, GravityAlongOtherBaseAxesAndTheProcedureAdapter) {
  // Gravity along the base tangent (hanging wire) and sideways; the adapter gives the same a.
  const Vec6 a_hat = (Vec6() << -0.2, 1.0, 0.5, 0.0, -1.0, 1.5).finished();
  for (const Vec3& g : {Vec3(-sim::kStandardGravity, 0, 0), Vec3(0, sim::kStandardGravity, 0)}) {
    const Case c = make_case(a_hat, g);
    const auto r = sensing::fit_loaded_shape(c.params, c.rho_a, c.g, c.markers, std::nullopt);
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_LT(r.rms, 2e-6);
    // Torsion is weakly seen by a near-planar shape: a looser bound, still far below the seed's.
    const double d = rod::distance(c.params, r.a, c.a);
    EXPECT_LT(d, 1e-3);
    EXPECT_LT(d, 1e-2 * rod::distance(c.params, r.seed_a, c.a));
    const sensing::ModelFit f =
        sensing::make_loaded_model_wrench(c.params, c.rho_a, c.g)(c.markers, std::nullopt);
    ASSERT_TRUE(f.ok) << f.error;
    EXPECT_EQ(f.a, r.a);
    EXPECT_EQ(f.rms_m, r.rms);
  }
}

TEST(LoadedModelWrench, ZeroWeightIsTheGravityFreeFit) {
  // ρA = 0: the loaded model is the gravity-free model, both fits agree (integration error).
  const Case c = make_case((Vec6() << 0.1, 0.5, -1.0, 0.5, 1.0, 2.0).finished(), kGravityDown);
  const auto r = sensing::fit_loaded_shape(c.params, 0.0, c.g, c.markers, std::nullopt);
  ASSERT_TRUE(r.ok) << r.error;
  const rod::FitResult gf = rod::fit_shape(c.params, c.markers);
  ASSERT_TRUE(gf.ok);
  EXPECT_LT(rod::distance(c.params, r.a, gf.a), 1e-3);
  EXPECT_LE(r.rms, gf.rms * (1 + 1e-6) + 1e-7);
}

TEST(LoadedModelWrench, BadInputIsAFlaggedResult) {
  const Case c = make_case((Vec6() << 0.1, 0.5, -1.0, 0.5, 1.0, 2.0).finished(), kGravityDown);
  auto bad = c.markers;
  bad[3].x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sensing::fit_loaded_shape(c.params, c.rho_a, c.g, bad, std::nullopt).ok);
  EXPECT_FALSE(sensing::fit_loaded_shape(c.params, -1.0, c.g, c.markers, std::nullopt).ok);
  EXPECT_FALSE(
      sensing::fit_loaded_shape(c.params, c.rho_a, Vec3(0, 0, std::nan("")), c.markers, std::nullopt).ok);
  const std::vector<Vec3> two(c.markers.begin(), c.markers.begin() + 2);
  const auto r = sensing::fit_loaded_shape(c.params, c.rho_a, c.g, two, std::nullopt);
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.error.empty());
  rod::WireParams p = c.params;
  p.L = -1;
  EXPECT_FALSE(sensing::fit_loaded_shape(p, c.rho_a, c.g, c.markers, std::nullopt).ok);
}

}  // namespace
