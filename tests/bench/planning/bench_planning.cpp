// Planning benchmark: narrow passage and open scene, 20 runs each (one seeded process: OMPL's
// seed is process-wide, so run k of a scene draws the k-th stream after the runs before it).
// Counters: success rate, median and max planning time (s, solve() only, 5 s limit), median and
// max total time per request (validation + solve + post-processing), median post-processing
// time, validity checks per second (cached or not) and forward-model evaluations per second over
// the whole request. "RRTstar" is the default (RRTConnect-seeded RRT*); "RRTstar_plain" is
// single-tree RRT* from the start, for reference. "*_loaded" plans with the gravity-loaded
// model (make_loaded_rod_model, g along −z of the base frame) between the heavy wire's
// equilibria at the scene's start and goal poses: "narrow_loaded" for the scene's 2 mm wire
// with its 5 mm margin, "narrow3mm_loaded" / "narrow3mm15_loaded" for the 3 mm preset with a
// 10 / 15 mm margin (the settings of `ftwire experiment plan` in the README).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ftwire/planning/heavy_problem.hpp"
#include "ftwire/planning/planner.hpp"
#include "ftwire/planning/problem.hpp"
#include "ftwire/sim/presets.hpp"

namespace ftwire::planning {
namespace {

constexpr int kRuns = 20;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void run(benchmark::State& state, const std::string& scene, std::string planner_name,
         const std::string& preset = "nitinol-2mm-820", double margin = 0.010) {
  Problem p = load_problem(std::string(FTWIRE_SOURCE_DIR) + "/deploy/scenes/" + scene + ".yaml");
  if (planner_name == "RRTstar_plain") {
    planner_name = "RRTstar";
    p.config.seed_rrtstar = false;
  }
  std::shared_ptr<WireModel> model = make_rod_model(p.wire, 50);
  if (planner_name.ends_with("_loaded")) {
    planner_name = planner_name.substr(0, planner_name.size() - 7);
    const sim::Wire heavy = sim::preset(preset);
    if (preset != "nitinol-2mm-820") {  // the preset's wire, the same normalised start and goal
      rod::WireParams w = p.wire;
      w.c = heavy.c;
      w.L = heavy.L;
      w.radius = heavy.radius;
      p = rescaled_problem(p, w);
      p.config.collision_margin = margin;
    }
    const Vec3 g(0.0, 0.0, -9.80665);
    const HeavyProblem h = heavy_problem(p, heavy.rho_a, g);
    if (!h.ok) {
      state.SkipWithError(h.error.c_str());
      return;
    }
    p = h.problem;
    model = make_loaded_rod_model(p.wire, heavy.rho_a, g, 50);
  }
  WirePlanner planner(model, p.scene, p.config);
  for (auto _ : state) {
    std::vector<double> times, totals, post;
    int ok = 0;
    long long checks = 0, evaluations = 0;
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
      totals.push_back(r.total_time);
      if (r.ok()) post.push_back(r.postprocess_time);
      checks += r.validity_checks;
      evaluations += r.model_evaluations;
      busy += r.total_time;
    }
    state.counters["success_rate"] = static_cast<double>(ok) / kRuns;
    state.counters["median_s"] = median(times);
    state.counters["max_s"] = *std::max_element(times.begin(), times.end());
    state.counters["median_total_s"] = median(totals);
    state.counters["max_total_s"] = *std::max_element(totals.begin(), totals.end());
    state.counters["median_post_s"] = post.empty() ? 0.0 : median(post);
    state.counters["checks_per_s"] = static_cast<double>(checks) / busy;
    state.counters["evals_per_s"] = static_cast<double>(evaluations) / busy;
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
BENCHMARK_CAPTURE(run, narrow_RRTstar_plain, std::string("narrow_passage"), std::string("RRTstar_plain"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, narrow_loaded_RRTstar, std::string("narrow_passage"), std::string("RRTstar_loaded"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, narrow3mm_loaded_RRTstar, std::string("narrow_passage"), std::string("RRTstar_loaded"),
                  std::string("nitinol-3mm-820"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, narrow3mm15_loaded_RRTstar, std::string("narrow_passage"),
                  std::string("RRTstar_loaded"), std::string("nitinol-3mm-820"), 0.015)
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, open_RRTstar, std::string("open"), std::string("RRTstar"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, open_RRTConnect, std::string("open"), std::string("RRTConnect"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(run, open_RRTstar_plain, std::string("open"), std::string("RRTstar_plain"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

int main(int argc, char** argv) {
  ftwire::planning::seed_ompl(1);  // before anything creates an OMPL RNG
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
