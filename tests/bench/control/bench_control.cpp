// Controller step cost, single thread: one compute_step (Γ and J at the measured state) plus the
// predicted-stability check, with the weightless and the gravity-loaded model (Nitinol 3 mm,
// 0.82 m). ftwire-arm runs one per gripper command, after the arm settles and n wire states are
// averaged (≥ 50 ms at 100 Hz): the step must stay far below that.
#include <benchmark/benchmark.h>

#include "ftwire/control/control_law.hpp"
#include "ftwire/control/safety.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sim/presets.hpp"

namespace {

using namespace ftwire;
using namespace ftwire::control;

struct Setup {
  rod::WireParams p;
  Loading load;
  Vec6 a, g;
  Setup() {
    const sim::Wire w = sim::preset("nitinol-3mm-820");
    p.c = w.c;
    p.L = w.L;
    load = Loading{w.rho_a, Vec3(0.0, 0.0, -sim::kStandardGravity)};
    a = rod::denormalise(p, (Vec6() << 0.3, 1.0, -0.4, 1.5, 3.0, -1.0).finished());
    g = rod::denormalise(p, (Vec6() << 0.1, 1.3, -0.1, 1.0, 3.4, -0.6).finished());
  }
};

void run(benchmark::State& st, bool loaded, Prediction how) {
  const Setup s;
  const Loading load = loaded ? s.load : Loading{};
  for (auto _ : st) {
    const Step step = compute_step(s.p, s.a, s.g, 0.2, StepLimits{}, load);
    benchmark::DoNotOptimize(check_predicted_stability(s.p, step, how, load));
  }
}

void BM_StepWeightless(benchmark::State& st) { run(st, false, Prediction::kLinear); }
void BM_StepLoaded(benchmark::State& st) { run(st, true, Prediction::kLinear); }
void BM_StepLoadedShoot(benchmark::State& st) { run(st, true, Prediction::kShoot); }
BENCHMARK(BM_StepWeightless)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepLoaded)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepLoadedShoot)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
