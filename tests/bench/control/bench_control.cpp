// Controller step cost, single thread: one compute_step (Γ and J at the measured state) plus the
// predicted-stability check, with the weightless and the gravity-loaded model (Nitinol 3 mm,
// 0.82 m). ftwire-arm runs one per gripper command, after the arm settles and n wire states are
// averaged (≥ 50 ms at 100 Hz): the step must stay far below that.
#include <benchmark/benchmark.h>

#include <cmath>
#include <optional>

#include "ftwire/control/control_law.hpp"
#include "ftwire/control/forward_model.hpp"
#include "ftwire/control/fused_feedback.hpp"
#include "ftwire/control/motion_jacobian.hpp"
#include "ftwire/control/safety.hpp"
#include "ftwire/geometry/se3.hpp"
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

// The collision detector's motion Jacobian (motion_jacobian.hpp), evaluated by ftwire-shape for
// every arm state while the arm moves (50 Hz in the demo): a 20 ms step of a 0.15 m/s, 1 rad/s
// motion from the previous pose (warm start), then J at the new equilibrium.
void motion_jacobian(benchmark::State& st, bool loaded) {
  const Setup s;
  const Loading load = loaded ? s.load : Loading{};
  const ModelPoint m0 = evaluate_model(s.p, load, s.a, false, false);
  const Vec6 step = (Vec6() << 0.02, -0.01, 0.01, 0.003, -0.002, 0.001).finished();  // rad, m per 20 ms
  MotionJacobian mj(s.p, load);
  Pose b = m0.tip;
  (void)mj.at(b, s.a);
  int k = 0;
  for (auto _ : st) {
    // Back and forth over 10 steps, so the configuration stays near a.
    b = b * geometry::exp_se3(((k++ / 10) % 2 == 0 ? 1.0 : -1.0) * step);
    benchmark::DoNotOptimize(mj.at(b, s.a));
  }
}
void BM_MotionJacobianWeightless(benchmark::State& st) { motion_jacobian(st, false); }
void BM_MotionJacobianLoaded(benchmark::State& st) { motion_jacobian(st, true); }
BENCHMARK(BM_MotionJacobianWeightless)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MotionJacobianLoaded)->Unit(benchmark::kMicrosecond);
/// One feedback fusion (averaged wrench + measured pose, bias tracker), soft 2 mm wire under its
/// weight: cold (from the measured wrench, as ftwire-arm after each step) and warm (from the
/// previous estimate, as ftwire-shape at rest, once per sample).
void fusion(benchmark::State& st, bool warm) {
  const sim::Wire w = sim::preset("nitinol-2mm-820");
  rod::WireParams p;
  p.c = w.c;
  p.L = w.L;
  const Loading load{w.rho_a, Vec3(0.0, 0.0, -sim::kStandardGravity)};
  const Vec6 a = rod::denormalise(p, (Vec6() << 0.4, 1.2, -0.6, 1.5, -1.0, 0.8).finished());
  const auto f = evaluate_model(p, load, a, false, false);
  if (!f.ok) {
    st.SkipWithError(f.error.c_str());
    return;
  }
  const FusionConfig cfg;
  const Vec6 measured = a + rod::denormalise(p, Vec6::Constant(0.1));  // noise of 0.1 per axis
  const Vec6 sd = cfg.sample_std / std::sqrt(10.0);
  const Mat6 cov = Vec6(sd.cwiseAbs2()).asDiagonal();
  const auto first = fused_feedback(p, load, cfg, measured, cov, 10, f.tip);
  const std::optional<Vec6> seed = warm ? std::optional<Vec6>(first.a) : std::nullopt;
  for (auto _ : st) {
    BiasTracker bias(cfg.bias_std, cfg.drift_std);
    benchmark::DoNotOptimize(fused_feedback(p, load, cfg, measured, cov, 10, f.tip, seed, &bias, true));
  }
}
void BM_FusionCold(benchmark::State& st) { fusion(st, false); }
void BM_FusionWarm(benchmark::State& st) { fusion(st, true); }
BENCHMARK(BM_FusionCold)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FusionWarm)->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
