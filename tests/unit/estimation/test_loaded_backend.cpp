/// The loaded backend (gravity-loaded rod of the simulator): the gravity-free limit equals the
/// analytic backend up to integration error (both fourth order), closed forms of the loaded rod
/// (hanging wire, small-load cantilever), the tip equals the simulator's equilibrium pose for the
/// equilibrium wrench, and bad options are refused with a one-line error.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/estimation/loaded_backend.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "ftwire/sim/presets.hpp"
#include "ftwire/sim/world.hpp"

namespace ftwire::estimation {
namespace {

constexpr double kG = 9.80665;
const Vec6 kA = (Vec6() << 0.01, 0.02, 0.03, -0.05, 0.04, 0.02).finished();

double max_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

// Largest point distance between the loaded backend (weight switched off by `rho_a` = 0 or
// g = 0) and the analytic backend, both with `steps` fixed steps.
double weightless_gap(double rho_a, const Vec3& g, int steps, bool* same_stability = nullptr) {
  ShapeOptions o;
  o.points = 41;
  o.steps = steps;
  o.line_density_kg_m = rho_a;
  o.gravity_base = g;
  LoadedBackend loaded(rod::WireParams{}, o);
  AnalyticBackend analytic(rod::WireParams{}, o);
  const auto el = loaded.estimate(kA);
  const auto ea = analytic.estimate(kA);
  EXPECT_TRUE(el.ok) << el.error;
  EXPECT_TRUE(ea.ok) << ea.error;
  if (same_stability != nullptr) *same_stability = el.stable == ea.stable && el.singular == ea.singular;
  EXPECT_LT((el.tip.translation() - el.points.back()).norm(), 1e-12);
  return max_distance(el.points, ea.points);
}

TEST(LoadedBackend, WeightlessEqualsAnalyticToIntegrationError) {
  const double L = rod::WireParams{}.L;
  for (const auto& [rho, g] : {std::pair{0.0, Vec3(0, 0, -kG)}, std::pair{0.05, Vec3::Zero().eval()}}) {
    bool same = false;
    const double d200 = weightless_gap(rho, g, 200, &same);
    const double d400 = weightless_gap(rho, g, 400);
    EXPECT_TRUE(same) << "stability / singular flags differ";
    // Two different schemes on the same ODE (the loaded backend's sixth-order step, the analytic
    // backend's Lie-group RK4): they agree to O(h⁴) (h = L/200, curvatures ~ 1/m: ~1e-12 m);
    // 1e-9·L leaves a margin of ~500. Doubling the steps must shrink the gap about 16× (≥ 8× asserted) unless
    // it is already at round-off.
    EXPECT_LT(d200, 1e-9 * L) << "rho " << rho;
    EXPECT_TRUE(d400 < d200 / 8.0 || d400 < 1e-12 * L) << "d200 " << d200 << " d400 " << d400;
  }
}

TEST(LoadedBackend, HangingWireIsStraightUnderItsWeight) {
  // Base frame with e1 along gravity, the base holds the whole weight: f1 = ρA g L (the wire
  // below pulls), no torque. Closed form: straight wire along e1, tip frame = translation L e1.
  ShapeOptions o;
  o.points = 21;
  o.stability = false;
  o.line_density_kg_m = 0.024;
  o.gravity_base = Vec3(kG, 0, 0);
  const rod::WireParams p;
  LoadedBackend b(p, o);
  EXPECT_EQ(b.model(), "kirchhoff-loaded");
  Vec6 a = Vec6::Zero();
  a(3) = 0.024 * kG * p.L;
  const auto e = b.estimate(a);
  ASSERT_TRUE(e.ok) << e.error;
  ASSERT_EQ(e.points.size(), 21u);
  for (std::size_t k = 0; k < e.points.size(); ++k)
    EXPECT_LT((e.points[k] - Vec3(p.L * static_cast<double>(k) / 20.0, 0, 0)).norm(), 1e-12) << k;
  EXPECT_LT((e.tip.linear() - Mat3::Identity()).norm(), 1e-12);
}

TEST(LoadedBackend, SmallLoadCantileverMatchesBeamTheory) {
  // Horizontal clamped wire (e1 horizontal, gravity −e3), free tip. Base wrench of the weight
  // w = ρA g: F = −w L e3, torque about e2 = w L²/2 (the straight-beam statics). Euler–Bernoulli
  // tip deflection −w L⁴ / (8 c2) = −γ L / 8 with γ = w L³ / c2; the relative error of the
  // linear theory (and of the straight-beam wrench) is O(γ) = 1e-3, asserted at 1 %.
  const rod::WireParams p;
  const double gamma = 1e-3;
  const double w = gamma * p.c(1) / (p.L * p.L * p.L);  // N/m
  ShapeOptions o;
  o.points = 11;
  o.stability = false;
  o.line_density_kg_m = w / kG;
  o.gravity_base = Vec3(0, 0, -kG);
  LoadedBackend b(p, o);
  Vec6 a = Vec6::Zero();
  a(1) = w * p.L * p.L / 2.0;
  a(5) = -w * p.L;
  const auto e = b.estimate(a);
  ASSERT_TRUE(e.ok) << e.error;
  const double expected = -gamma * p.L / 8.0;
  EXPECT_NEAR(e.tip.translation().z(), expected, 0.01 * std::abs(expected));
  EXPECT_NEAR(e.tip.translation().y(), 0.0, 1e-12);
  // Gravity follows the base orientation: upside down the wire bends up by the same amount
  // under the mirrored wrench.
  ASSERT_FALSE(b.set_gravity_base(Vec3(0, 0, kG)).has_value());
  Vec6 m = a;
  m(1) = -a(1);
  m(5) = -a(5);
  const auto u = b.estimate(m);
  ASSERT_TRUE(u.ok) << u.error;
  EXPECT_NEAR(u.tip.translation().z(), -e.tip.translation().z(), 1e-12);
}

TEST(LoadedBackend, TipEqualsSimulatorEquilibrium) {
  // The simulator's own problem: the heavy 2 mm wire (γ ≫ 1) held at a pose b, base gripper in
  // the world's default orientation. The equilibrium wrench a fed back must give the tip b.
  const sim::Wire wire = sim::preset("nitinol-2mm-820");
  ASSERT_GT(sim::gravity_number(wire), 1.0);
  const Vec3 g_base = rod::gravity_in_base(sim::WorldConfig::default_base(), Vec3(0, 0, -kG));
  rod::WireParams p;
  p.c = wire.c;
  p.L = wire.L;
  p.u_rest = wire.u_rest;
  p.radius = wire.radius;
  rod::ForwardOptions fo;
  fo.points = 2;
  const Vec6 a0 = (Vec6() << 0.0, 0.01, 0.005, -0.05, 0.02, 0.03).finished();
  const Pose b = rod::forward(p, a0, fo).tip;  // a reachable pose
  const sim::Equilibrium eq = sim::solve_cold(wire, g_base, b);
  ASSERT_TRUE(eq.converged) << eq.error;

  ShapeOptions o;
  o.points = 41;
  o.steps = 400;  // a fine grid: agreement to the solver's own truncation error (≤ 5e-7·L)
  o.line_density_kg_m = wire.rho_a;
  o.gravity_base = g_base;
  LoadedBackend loaded(p, o);
  const auto e = loaded.estimate(eq.a);
  ASSERT_TRUE(e.ok) << e.error;
  EXPECT_LT(sim::pose_residual(wire, b, e.tip), 2e-6);
  EXPECT_EQ(e.stable, eq.stable);
  // Default step rule: the same pose to integration error.
  o.steps = 0;
  LoadedBackend fine(p, o);
  EXPECT_LT(sim::pose_residual(wire, b, fine.estimate(eq.a).tip), 1e-6);
  // The gravity-free model misses b by far more: the test sees the weight.
  AnalyticBackend analytic(p, o);
  const auto ea = analytic.estimate(eq.a);
  ASSERT_TRUE(ea.ok) << ea.error;
  EXPECT_GT((ea.tip.translation() - b.translation()).norm(), 0.01);
  // Weight off (gravity zero at run time): back to the analytic shape.
  ASSERT_FALSE(fine.set_gravity_base(Vec3::Zero()).has_value());
  // (the weight-free shape at this large wrench bends more: O(h⁴) is ~1e-9 m here, 1e-8·L allowed)
  EXPECT_LT(max_distance(fine.estimate(eq.a).points, ea.points), 1e-8 * p.L);
}

TEST(LoadedBackend, BadOptionsAndInputsAreOneLineErrors) {
  std::string error;
  ShapeOptions o;
  o.line_density_kg_m = -0.01;
  EXPECT_EQ(make_backend("loaded", rod::WireParams{}, o, error), nullptr);
  EXPECT_NE(error.find("line_density_kg_m"), std::string::npos) << error;
  o.line_density_kg_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(make_backend("loaded", rod::WireParams{}, o, error), nullptr);
  EXPECT_NE(error.find("line_density_kg_m"), std::string::npos) << error;
  o.line_density_kg_m = 0.02;
  o.gravity_base = Vec3(0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_EQ(make_backend("loaded", rod::WireParams{}, o, error), nullptr);
  EXPECT_NE(error.find("gravity_base"), std::string::npos) << error;
  error.clear();
  EXPECT_EQ(make_backend("heavy", rod::WireParams{}, ShapeOptions{}, error), nullptr);
  EXPECT_NE(error.find("loaded"), std::string::npos) << "the error lists the known names: " << error;

  o.gravity_base = Vec3(0, 0, -kG);
  auto be = make_backend("loaded", rod::WireParams{}, o, error);
  ASSERT_NE(be, nullptr) << error;
  auto* lb = dynamic_cast<LoadedBackend*>(be.get());
  ASSERT_NE(lb, nullptr);
  EXPECT_TRUE(lb->set_gravity_base(Vec3(std::nan(""), 0, 0)).has_value());
  EXPECT_EQ(lb->gravity_base(), Vec3(0, 0, -kG)) << "a refused gravity must keep the previous one";
  rod::WireParams bad;
  bad.L = -1.0;
  EXPECT_TRUE(be->set_params(bad).has_value());
  EXPECT_DOUBLE_EQ(be->params().L, rod::WireParams{}.L);
  Vec6 a = kA;
  a(4) = std::numeric_limits<double>::infinity();
  const auto e = be->estimate(a);
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.error.find('\n'), std::string::npos);
  EXPECT_FALSE(e.error.empty());
}

}  // namespace
}  // namespace ftwire::estimation
