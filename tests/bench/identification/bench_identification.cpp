/// bench_identification: compute per Estimator::update() at 20 particles, single thread
/// (issue 6 target ≤ 200 ms), for both costs and several sample counts.
#include <benchmark/benchmark.h>

#include "ftwire/identification/estimator.hpp"
#include "synthetic.hpp"

using namespace ftwire;
using namespace ftwire::identification;
namespace syn = ftwire::identification::testing;

namespace {

void BM_Update(benchmark::State& state) {
  // 0 absolute, 1 differential, 2 absolute with the gravity-loaded model and noise weighting.
  const auto kind = state.range(0) == 1 ? CostKind::kDifferential : CostKind::kAbsolute;
  const bool loaded = state.range(0) == 2;
  const int n = static_cast<int>(state.range(1));
  const rod::WireParams truth = syn::params_of(syn::nitinol_presets()[1]);
  const auto traj = syn::make_trajectory(truth, n, 11, syn::default_noise());
  EstimatorConfig cfg;
  cfg.cost.kind = kind;
  cfg.pso.particles = 20;
  if (loaded) {
    cfg.cost.gravity.enabled = true;
    cfg.cost.gravity.line_density_kg_m = 0.02026;  // Nitinol 2 mm (timing only)
    cfg.cost.noise.enabled = true;
  }
  Estimator est(cfg);
  for (const auto& s : traj.noisy) est.add_sample(s);
  est.update();  // warm: the online steady state has a swarm already
  for (auto _ : state) {
    const Estimate& e = est.update();
    benchmark::DoNotOptimize(e.c.data());
  }
  state.SetLabel(loaded                        ? "absolute+gravity+noise"
                 : kind == CostKind::kAbsolute ? "absolute"
                                               : "differential");
  state.counters["samples"] = n;
}

}  // namespace

BENCHMARK(BM_Update)
    ->ArgsProduct({{0, 1, 2}, {5, 10, 30, 60}})
    ->ArgNames({"variant", "samples"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(5);

BENCHMARK_MAIN();
