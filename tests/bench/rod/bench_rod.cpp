// Rod model benchmarks (issue 3 §6), single thread. Targets on the 2-core reference machine:
// forward shape m = 100 ≤ 10 µs; shape + J(L) + stability ≤ 60 µs; shooting from a 5 % seed
// ≤ 1 ms; shape fit of 11 markers from a cold start ≤ 20 ms.
#include <benchmark/benchmark.h>

#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/shooting.hpp"

namespace {

using namespace ftwire::rod;

WireParams wire() { return WireParams{}; }  // Nitinol 2 mm, L = 0.82 m

Vec6 typical() {
  Vec6 a;
  a << -0.06, 0.35, 0.63, -3.3, 0.7, -0.36;  // a strongly bent real-data-like wrench
  return a;
}

void BM_ForwardShape(benchmark::State& st) {
  const WireParams p = wire();
  ForwardOptions o;
  o.points = 100;
  o.jacobian = false;
  o.stability = false;
  o.self_intersection = false;
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, typical(), o));
}
BENCHMARK(BM_ForwardShape)->Unit(benchmark::kMicrosecond);

void BM_ForwardShapeJacobianStability(benchmark::State& st) {
  const WireParams p = wire();
  ForwardOptions o;
  o.points = 100;
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, typical(), o));
}
BENCHMARK(BM_ForwardShapeJacobianStability)->Unit(benchmark::kMicrosecond);

/// Moderately bent wrench (λ ≈ 9 → default 99 steps at m = 100), for comparison.
Vec6 moderate() {
  Vec6 a;
  a << 0.03, 0.1, 0.05, -0.6, 0.4, -0.2;
  return a;
}

void BM_ForwardShapeModerate(benchmark::State& st) {
  const WireParams p = wire();
  ForwardOptions o;
  o.points = 100;
  o.jacobian = false;
  o.stability = false;
  o.self_intersection = false;
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, moderate(), o));
}
BENCHMARK(BM_ForwardShapeModerate)->Unit(benchmark::kMicrosecond);

void BM_ForwardShapeJacobianStabilityModerate(benchmark::State& st) {
  const WireParams p = wire();
  ForwardOptions o;
  o.points = 100;
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, moderate(), o));
}
BENCHMARK(BM_ForwardShapeJacobianStabilityModerate)->Unit(benchmark::kMicrosecond);

/// The same rod under its weight (Nitinol 2 mm: ρA = 0.02026 kg/m, g along −z of the base
/// frame, γ ≈ 2): one model, its loaded sixth-order step (issue 13 target: ≤ 1.5× weightless).
ForwardOptions loaded_options() {
  ForwardOptions o;
  o.points = 100;
  o.load = Vec3(0.0, 0.0, -0.02026 * 9.80665);
  return o;
}

void BM_ForwardShapeJacobianStabilityLoaded(benchmark::State& st) {
  const WireParams p = wire();
  const ForwardOptions o = loaded_options();
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, typical(), o));
}
BENCHMARK(BM_ForwardShapeJacobianStabilityLoaded)->Unit(benchmark::kMicrosecond);

void BM_ForwardShapeJacobianStabilityModerateLoaded(benchmark::State& st) {
  const WireParams p = wire();
  const ForwardOptions o = loaded_options();
  for (auto _ : st) benchmark::DoNotOptimize(forward(p, moderate(), o));
}
BENCHMARK(BM_ForwardShapeJacobianStabilityModerateLoaded)->Unit(benchmark::kMicrosecond);

void BM_ShootFromFivePercentSeed(benchmark::State& st) {
  const WireParams p = wire();
  Vec6 a;
  a << 0.03, 0.1, 0.05, -0.6, 0.4, -0.2;
  const Pose b = forward(p, a).tip;
  Vec6 seed = a;
  const double s[6] = {1.05, 0.95, 1.05, 0.95, 1.05, 0.95};
  for (int i = 0; i < 6; ++i) seed(i) *= s[i];
  for (auto _ : st) benchmark::DoNotOptimize(shoot(p, b, seed));
}
BENCHMARK(BM_ShootFromFivePercentSeed)->Unit(benchmark::kMicrosecond);

void BM_FitElevenMarkersCold(benchmark::State& st) {
  const WireParams p = wire();
  ForwardOptions o;
  o.points = 11;
  const ForwardResult r = forward(p, typical(), o);
  FitOptions fo;
  fo.ordered = true;
  for (auto _ : st) benchmark::DoNotOptimize(fit_shape(p, r.points, fo));
}
BENCHMARK(BM_FitElevenMarkersCold)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
