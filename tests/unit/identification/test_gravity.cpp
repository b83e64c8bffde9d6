/// The gravity-aware identification model (gravity.hpp, model.hpp): it reduces to the
/// gravity-free model without weight, its Jacobian is the derivative of its tip, and on data of a
/// wire that sags under its own weight it recovers η where the gravity-free model is biased.
/// Data: tips from the loaded rod integrated with 10× the estimator's step count (not the
/// model being fitted), a random walk through stable configurations.
#include <gtest/gtest.h>

#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/estimator.hpp"
#include "ftwire/identification/model.hpp"
#include "ftwire/identification/persistence.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "synthetic.hpp"

namespace ftwire::identification {
namespace {

namespace syn = testing;

/// Nitinol 2 mm, 0.82 m: the preset where gravity matters most (ρA of common/sim's presets).
constexpr double kRhoA2mm = 0.02026;

rod::WireParams truth_2mm_820() { return syn::params_of(syn::nitinol_presets()[1]); }

/// Random walk of n stable loaded configurations (normalised step `step`), gravity g_base.
std::vector<Sample> loaded_walk(const rod::WireParams& truth, double rho_a, const Vec3& g_base, int n,
                                std::uint64_t seed, double step = 0.5) {
  rod::ForwardOptions ro;
  ro.points = 2;
  ro.steps = 400;
  ro.self_intersection = false;
  ro.load = rod::weight(rho_a, g_base);
  Rng rng(seed);
  Vec6 a_hat = (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished();
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    bool found = false;
    for (int attempt = 0; attempt < 300 && !found; ++attempt) {
      Vec6 trial = a_hat;
      if (i > 0 || attempt > 0) {
        for (int k = 0; k < 6; ++k) trial[k] += step * rng.normal();
      }
      const Vec6 a = rod::denormalise(truth, trial);
      if (rod::is_singular(truth, a)) continue;
      const rod::ForwardResult r = rod::forward(truth, a, ro);
      if (!r.ok || !r.stable) continue;
      Sample s;
      s.t = 0.1 * i;
      s.a = a;
      s.b = r.tip;
      s.gravity_base = g_base;
      out.push_back(s);
      a_hat = trial;
      found = true;
    }
    if (!found) throw std::runtime_error("loaded_walk: no stable step from sample " + std::to_string(i));
  }
  return out;
}

EstimatorConfig loaded_config(CostKind kind, double rho_a) {
  EstimatorConfig c;
  c.cost.kind = kind;
  c.cost.gravity.enabled = true;
  c.cost.gravity.line_density_kg_m = rho_a;
  return c;
}

const Vec3 kDown(0.0, 0.0, -kStandardGravity);

TEST(GravityModel, WithoutWeightItIsTheGravityFreeModel) {
  const rod::WireParams p = truth_2mm_820();
  const Vec6 a = rod::denormalise(p, (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished());
  CostOptions free;
  free.integrator_steps = 400;
  CostOptions loaded;
  loaded.gravity.enabled = true;
  loaded.gravity.line_density_kg_m = kRhoA2mm;
  loaded.gravity.steps = 400;
  ModelPoint m0;
  ModelPoint m1;
  ASSERT_TRUE(evaluate_model(p, free, a, true, std::nullopt, m0));
  ASSERT_TRUE(evaluate_model(p, loaded, a, true, Vec3::Zero(), m1));
  EXPECT_LT((m0.tip.matrix() - m1.tip.matrix()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((m0.jacobian - m1.jacobian).norm(), 1e-6 * m0.jacobian.norm());
  // With weight the tip moves by centimetres (the bias a gravity-free estimate absorbs).
  ASSERT_TRUE(evaluate_model(p, loaded, a, false, kDown, m1));
  EXPECT_GT((m0.tip.translation() - m1.tip.translation()).norm(), 0.01);
}

TEST(GravityModel, LoadedJacobianIsTheDerivativeOfTheLoadedTip) {
  const rod::WireParams p = truth_2mm_820();
  const Vec6 a = rod::denormalise(p, (Vec6() << 0.8, 2.0, -1.5, 1.0, 3.0, -2.0).finished());
  CostOptions opt;
  opt.gravity.enabled = true;
  opt.gravity.line_density_kg_m = kRhoA2mm;
  opt.gravity.steps = 400;
  const Vec3 g(2.0, -3.0, -9.0);
  ModelPoint m;
  ASSERT_TRUE(evaluate_model(p, opt, a, true, g, m));
  for (int k = 0; k < 6; ++k) {
    const double h = 1e-6 * (k < 3 ? p.c.y() / p.L : p.c.y() / (p.L * p.L));
    Vec6 ap = a;
    Vec6 am = a;
    ap[k] += h;
    am[k] -= h;
    ModelPoint mp;
    ModelPoint mm;
    ASSERT_TRUE(evaluate_model(p, opt, ap, false, g, mp));
    ASSERT_TRUE(evaluate_model(p, opt, am, false, g, mm));
    const Vec6 fd =
        (geometry::log_se3(m.tip.inverse() * mp.tip) - geometry::log_se3(m.tip.inverse() * mm.tip)) /
        (2.0 * h);
    EXPECT_LT((fd - m.jacobian.col(k)).norm(), 1e-5 * m.jacobian.col(k).norm() + 1e-9) << "column " << k;
  }
}

TEST(GravityAware, RecoversASaggingWireWhereTheGravityFreeModelIsBiased) {
  const rod::WireParams truth = truth_2mm_820();
  const auto samples = loaded_walk(truth, kRhoA2mm, kDown, 6, 3);
  const Estimate e = identify(samples, loaded_config(CostKind::kAbsolute, kRhoA2mm));
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT(syn::max_relative_error(e.c, e.L, truth), 0.002);
  EXPECT_TRUE(e.converged);
  EstimatorConfig free;
  free.cost.kind = CostKind::kAbsolute;
  const Estimate b = identify(samples, free);
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_GT(syn::max_relative_error(b.c, b.L, truth), 0.03) << "gravity should bias the gravity-free model";
}

TEST(GravityAware, DifferentialCostWithTheLoadedJacobian) {
  const rod::WireParams truth = truth_2mm_820();
  const auto samples = loaded_walk(truth, kRhoA2mm, kDown, 6, 5, 0.15);
  const Estimate e = identify(samples, loaded_config(CostKind::kDifferential, kRhoA2mm));
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT(syn::max_relative_error(e.c, e.L, truth), 0.01);
}

TEST(GravityAware, SampleGravityOverridesTheConfiguredDirection) {
  // A tilted base gripper: gravity 40° off the base z axis. The samples carry it; the configured
  // default (straight down) must not be used for them.
  const rod::WireParams truth = truth_2mm_820();
  const Vec3 g_tilted = kStandardGravity * Vec3(std::sin(0.7), 0.0, -std::cos(0.7));
  auto samples = loaded_walk(truth, kRhoA2mm, g_tilted, 6, 7);
  const EstimatorConfig cfg = loaded_config(CostKind::kAbsolute, kRhoA2mm);
  const Estimate e = identify(samples, cfg);
  ASSERT_TRUE(e.ok()) << e.message;
  EXPECT_LT(syn::max_relative_error(e.c, e.L, truth), 0.002);
  // Without the per-sample gravity the configured direction is used: the wrong one here...
  for (auto& s : samples) s.gravity_base.reset();
  const Estimate wrong = identify(samples, cfg);
  ASSERT_TRUE(wrong.ok()) << wrong.message;
  EXPECT_GT(wrong.cost, 100.0 * e.cost + 1e-8);
  // ...and the right one when configured.
  EstimatorConfig tilted = cfg;
  tilted.cost.gravity.gravity_base = g_tilted;
  const Estimate right = identify(samples, tilted);
  ASSERT_TRUE(right.ok()) << right.message;
  EXPECT_LT(syn::max_relative_error(right.c, right.L, truth), 0.002);
}

TEST(GravityModel, ConfigIsValidatedAndPersisted) {
  EstimatorConfig c;
  c.cost.gravity.enabled = true;
  ASSERT_TRUE(c.validate().has_value());
  EXPECT_NE(c.validate()->find("line_density_kg_m"), std::string::npos) << *c.validate();
  c.cost.gravity.line_density_kg_m = kRhoA2mm;
  c.cost.gravity.gravity_base = Vec3(1.0, 2.0, -9.0);
  c.cost.gravity.steps = 150;
  EXPECT_FALSE(c.validate().has_value());
  const EstimatorConfig r = config_from_json_text(config_to_json_text(c));
  EXPECT_TRUE(r.cost.gravity.enabled);
  EXPECT_EQ(r.cost.gravity.line_density_kg_m, kRhoA2mm);
  EXPECT_EQ(r.cost.gravity.gravity_base, c.cost.gravity.gravity_base);
  EXPECT_EQ(r.cost.gravity.steps, 150);
  // Off by default, also from an old file without the key.
  EXPECT_FALSE(config_from_json_text("{\"cost\": {\"kind\": \"absolute\"}}").cost.gravity.enabled);
  // A sample's gravity survives the state file; a non-finite one is refused.
  Estimator est(c);
  Sample s;
  s.b.translation() = Vec3(0.5, 0.1, 0.0);
  s.gravity_base = Vec3(0.5, -1.0, -9.7);
  ASSERT_FALSE(est.add_sample(s).has_value());
  const EstimatorState back = from_json_text(to_json_text(est.state()));
  ASSERT_EQ(back.samples.size(), 1u);
  ASSERT_TRUE(back.samples[0].gravity_base.has_value());
  EXPECT_EQ(*back.samples[0].gravity_base, *s.gravity_base);
  s.gravity_base = Vec3(0.0, std::nan(""), 0.0);
  EXPECT_TRUE(est.add_sample(s).has_value());
}

}  // namespace
}  // namespace ftwire::identification
