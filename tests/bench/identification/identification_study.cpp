/// identification_study: produces the measured tables of common/identification/README.md.
///   probe            model timing and cost sanity at the true parameters
///   compare [R]      differential vs absolute: error against samples and noise, time
///   table [R]        error against number of samples for the Nitinol presets (absolute cost)
/// R = repetitions (different trajectory seeds) per cell, reported as median and max.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ftwire/identification/absolute_cost.hpp"
#include "ftwire/identification/differential_cost.hpp"
#include "ftwire/identification/estimator.hpp"
#include "synthetic.hpp"

using namespace ftwire;
using namespace ftwire::identification;
namespace syn = ftwire::identification::testing;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Cell {
  std::vector<double> err;
  std::vector<double> seconds;
  int converged = 0;
  int failed = 0;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double maxv(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

Cell run_cell(const syn::Preset& preset, CostKind kind, int n, double noise_scale, int repeats, bool round) {
  Cell cell;
  const rod::WireParams truth = syn::params_of(preset);
  for (int r = 0; r < repeats; ++r) {
    const auto traj = syn::make_trajectory(truth, n, 1000 + static_cast<std::uint64_t>(r),
                                           syn::default_noise().scaled(noise_scale));
    EstimatorConfig cfg;
    cfg.cost.kind = kind;
    cfg.round = round;
    cfg.seed = 7 + static_cast<std::uint64_t>(r);
    const Estimate e = identify(traj.noisy, cfg);
    if (!e.ok()) {
      ++cell.failed;
      continue;
    }
    cell.err.push_back(100.0 * syn::max_relative_error(e.c, e.L, truth));
    cell.seconds.push_back(e.seconds);
    cell.converged += e.converged ? 1 : 0;
  }
  return cell;
}

void probe() {
  const syn::Preset p = syn::nitinol_presets()[1];
  const rod::WireParams truth = syn::params_of(p);
  const auto traj = syn::make_trajectory(truth, 10, 1, syn::Noise{});
  CostOptions opt;
  opt.length_scale_m = 0.55;
  for (int steps : {0, 50, 100, 200, 400}) {
    opt.integrator_steps = steps;
    Eigen::VectorXd r;
    double t0 = now();
    int reps = 20;
    for (int i = 0; i < reps; ++i) absolute_residuals(truth, traj.clean, opt, r);
    const double ta = (now() - t0) / reps / 10;
    const double ra = r.norm();
    t0 = now();
    for (int i = 0; i < reps; ++i) differential_residuals(truth, traj.clean, opt, r);
    const double td = (now() - t0) / reps / 9;
    std::printf("steps %4d: absolute |r| %.3e (%.1f us/sample)  differential |r| %.3e (%.1f us/pair)\n",
                steps, ra, ta * 1e6, r.norm(), td * 1e6);
  }
  // Finite-step model error of the differential cost against the step size.
  opt.integrator_steps = 400;
  for (double step : {0.8, 0.4, 0.2, 0.1}) {
    const auto t = syn::make_trajectory(truth, 6, 3, syn::Noise{}, step);
    Eigen::VectorXd r;
    opt.jacobian_point = JacobianPoint::kMidpoint;
    differential_residuals(truth, t.clean, opt, r);
    const double mid = r.norm();
    opt.jacobian_point = JacobianPoint::kStart;
    differential_residuals(truth, t.clean, opt, r);
    std::printf("step %.2f: differential |r| midpoint %.3e start %.3e\n", step, mid, r.norm());
  }
}

void compare(int repeats) {
  const syn::Preset p = syn::nitinol_presets()[1];
  std::printf("### Cost comparison, %s, general wire (4 parameters), %d trajectories per cell\n\n", p.name,
              repeats);
  std::printf(
      "| cost | noise | n=3 | n=5 | n=10 | n=20 | time/identify n=10 |\n|---|---|---|---|---|---|---|\n");
  for (CostKind kind : {CostKind::kDifferential, CostKind::kAbsolute}) {
    for (double noise : {0.0, 0.5, 1.0, 2.0}) {
      std::printf("| %s | %.1f× |", kind == CostKind::kDifferential ? "differential" : "absolute", noise);
      double t10 = 0.0;
      for (int n : {3, 5, 10, 20}) {
        const Cell c = run_cell(p, kind, n, noise, repeats, false);
        std::printf(" %.2f / %.2f%s |", median(c.err), maxv(c.err), c.failed ? " (fail)" : "");
        if (n == 10) t10 = median(c.seconds);
        std::fflush(stdout);
      }
      std::printf(" %.2f s |\n", t10);
    }
  }
  std::printf(
      "\ncells: median / max over trajectories of the largest relative error over (c1,c2,c3,L), %%\n");
}

void table(int repeats, CostKind kind) {
  std::printf("### Error against number of samples, %s cost, %d trajectories per cell, 1× default noise\n\n",
              kind == CostKind::kDifferential ? "differential" : "absolute", repeats);
  std::printf(
      "| preset | wire model | n=2 | n=3 | n=5 | n=10 | n=20 | converged at n=10 "
      "|\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& p : syn::nitinol_presets()) {
    for (bool round : {false, true}) {
      std::printf("| %s | %s |", p.name, round ? "round (c2=c3)" : "general");
      int conv10 = 0;
      for (int n : {2, 3, 5, 10, 20}) {
        const Cell c = run_cell(p, kind, n, 1.0, repeats, round);
        if (c.err.empty()) {
          std::printf(" — |");
        } else {
          std::printf(" %.2f / %.2f |", median(c.err), maxv(c.err));
        }
        if (n == 10) conv10 = c.converged;
        std::fflush(stdout);
      }
      std::printf(" %d/%d |\n", conv10, repeats);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "probe";
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  if (mode == "probe") probe();
  if (mode == "compare") compare(repeats);
  if (mode == "table") table(repeats, CostKind::kAbsolute);
  if (mode == "table-differential") table(repeats, CostKind::kDifferential);
  return 0;
}
