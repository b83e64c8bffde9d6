/// Equilibrium solve time per quasi-static step (one World step = one continuation call for a
/// 0.5 mm / 0.01 rad arm motion, i.e. 50 mm/s and 1 rad/s at 100 Hz), per preset; plus the
/// forward integration alone.
#include <benchmark/benchmark.h>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/sim/continuation.hpp"
#include "ftwire/sim/presets.hpp"

namespace {

using namespace ftwire::sim;
namespace rod = ftwire::rod;

const Vec3 kG(0, 0, -kStandardGravity);

Pose start_pose(const Wire& w) {
  Pose b = Pose::Identity();
  b.translation() = Vec3(0.6 * w.L, 0.1 * w.L, 0.0);
  b.linear() = Eigen::AngleAxisd(-0.6, Vec3::UnitZ()).toRotationMatrix();
  return b;
}

void BM_ForwardWithJacobianAndStability(benchmark::State& st) {
  const Wire w = wire_presets()[static_cast<std::size_t>(st.range(0))].wire;
  const Vec6 a = denormalise(w, (Vec6() << 0.2, 1.0, 3.0, -5.0, 2.0, 1.0).finished());
  const rod::WireParams p = w.params();
  const rod::ForwardOptions o = w.model_options(kG);
  for (auto _ : st) benchmark::DoNotOptimize(rod::forward(p, a, o));
  st.SetLabel(wire_presets()[static_cast<std::size_t>(st.range(0))].name);
}
BENCHMARK(BM_ForwardWithJacobianAndStability)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

void BM_EquilibriumStep(benchmark::State& st) {
  const Wire w = wire_presets()[static_cast<std::size_t>(st.range(0))].wire;
  Pose b = start_pose(w);
  const Equilibrium e = solve_cold(w, kG, b);
  if (!e.converged) {
    st.SkipWithError("cold start failed");
    return;
  }
  Vec6 a = e.a;
  // A slow circular sweep: 0.5 mm and 0.01 rad per step.
  Vec6 xi;
  xi << 0.0, 0.004, 0.009, 0.0003, 0.0004, 0.0;
  int k = 0;
  for (auto _ : st) {
    Vec6 step = xi;
    if ((k++ / 100) % 2) step = -xi;  // back and forth, stays in the same region
    const Pose b1 = b * ftwire::geometry::exp_se3(step);
    const ContinuationResult c = continue_motion(w, kG, a, b, b1);
    a = c.a;
    b = c.b;
    benchmark::DoNotOptimize(a);
  }
  st.SetLabel(wire_presets()[static_cast<std::size_t>(st.range(0))].name);
}
BENCHMARK(BM_EquilibriumStep)
    ->DenseRange(0, 5)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

/// Not a timing: the largest gravity-induced shape difference against the gravity-free model for
/// three representative held poses (same branch: the loaded solution is continued from the
/// gravity-free one by the gravity homotopy), reported as counters (mm, N, N·m).
void BM_GravityEffect(benchmark::State& st) {
  const Wire w = wire_presets()[static_cast<std::size_t>(st.range(0))].wire;
  std::vector<Pose> poses;
  poses.push_back(start_pose(w));
  Pose p2 = Pose::Identity();
  p2.translation() = Vec3(0.5 * w.L, 0.0, 0.25 * w.L);
  p2.linear() = Eigen::AngleAxisd(0.8, Vec3::UnitY()).toRotationMatrix() *
                Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  poses.push_back(p2);
  Pose p3 = Pose::Identity();
  p3.translation() = Vec3(0.75 * w.L, -0.2 * w.L, 0.05 * w.L);
  p3.linear() = Eigen::AngleAxisd(0.9, Vec3::UnitZ()).toRotationMatrix();
  poses.push_back(p3);
  double max_shape = 0.0, max_force = 0.0, max_torque = 0.0;
  int solved = 0;
  for (auto _ : st) {
    for (const Pose& b : poses) {
      const Equilibrium f = solve_gravity_free(w, b);
      if (!f.converged) continue;
      const Equilibrium e = add_gravity(w, kG, b, f.a);
      if (!e.converged) continue;
      ++solved;
      rod::ForwardOptions of = w.model_options(Vec3::Zero());
      of.points = 101;
      rod::ForwardOptions oe = w.model_options(kG);
      oe.points = 101;
      const rod::ForwardResult rf = rod::forward(w.params(), f.a, of);
      const rod::ForwardResult re = rod::forward(w.params(), e.a, oe);
      for (std::size_t i = 0; i < rf.points.size(); ++i)
        max_shape = std::max(max_shape, (rf.points[i] - re.points[i]).norm());
      max_force = std::max(max_force, (e.a.tail<3>() - f.a.tail<3>()).norm());
      max_torque = std::max(max_torque, (e.a.head<3>() - f.a.head<3>()).norm());
    }
  }
  st.counters["max_shape_mm"] = 1e3 * max_shape;
  st.counters["max_dforce_N"] = max_force;
  st.counters["max_dtorque_Nm"] = max_torque;
  st.counters["poses_solved"] = solved;
  st.counters["gravity_number"] = gravity_number(w);
  st.SetLabel(wire_presets()[static_cast<std::size_t>(st.range(0))].name);
}
BENCHMARK(BM_GravityEffect)->DenseRange(0, 5)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
