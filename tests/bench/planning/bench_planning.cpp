// Planning benchmark: narrow passage and open scene, 20 runs each (one seeded process: OMPL's
// seed is process-wide, so run k of a scene draws the k-th stream after the runs before it).
// Counters: success rate, median and max planning time (s, solve() only, 5 s limit), validity
// checks per second during solve() + post-processing.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ftwire/planning/planner.hpp"
#include "ftwire/planning/problem.hpp"

namespace ftwire::planning {
namespace {

constexpr int kRuns = 20;

void run(benchmark::State& state, const std::string& scene, const std::string& planner_name) {
  const Problem p = load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/" + scene + ".yaml");
  WirePlanner planner(make_rod_model(p.wire, 50), p.scene, p.config);
  for (auto _ : state) {
    std::vector<double> times;
    int ok = 0;
    long long checks = 0;
    double busy = 0.0;
    for (int k = 0; k < kRuns; ++k) {
      PlanRequest q;
      q.start = p.start;
      q.goal = GoalSpec::from_wrench(p.goal);
      q.planner = planner_name;
      q.time_limit = 5.0;
      const PlanResult r = planner.plan(q);
      ok += r.ok() ? 1 : 0;
      times.push_back(r.planning_time);
      checks += r.validity_checks;
      busy += r.total_time;
    }
    std::sort(times.begin(), times.end());
    state.counters["success_rate"] = static_cast<double>(ok) / kRuns;
    state.counters["median_s"] = 0.5 * (times[kRuns / 2 - 1] + times[kRuns / 2]);
    state.counters["max_s"] = times.back();
    state.counters["checks_per_s"] = static_cast<double>(checks) / busy;
  }
}

}  // namespace
}  // namespace ftwire::planning

using ftwire::planning::run;
BENCHMARK_CAPTURE(run, narrow_RRTstar, std::string("narrow_passage"), std::string("RRTstar"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, narrow_RRTConnect, std::string("narrow_passage"), std::string("RRTConnect"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, open_RRTstar, std::string("open"), std::string("RRTstar"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, open_RRTConnect, std::string("open"), std::string("RRTConnect"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
  ftwire::planning::seed_ompl(1);  // before anything creates an OMPL RNG
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
