#include "ftwire/planning/heavy_problem.hpp"

#include "ftwire/planning/model.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::planning {

Problem rescaled_problem(const Problem& problem, const rod::WireParams& wire) {
  Problem p = problem;
  p.start = rod::denormalise(wire, rod::normalise(problem.wire, problem.start));
  p.goal = rod::denormalise(wire, rod::normalise(problem.wire, problem.goal));
  p.wire = wire;
  return p;
}

HeavyProblem heavy_problem(const Problem& problem, double line_density_kg_m, const Vec3& gravity_base) {
  HeavyProblem h;
  h.problem = problem;
  const auto weightless = make_rod_model(problem.wire, 2);
  const auto fs = weightless->evaluate(problem.start);
  const auto fg = weightless->evaluate(problem.goal);
  if (!fs.ok || !fs.stable || !fg.ok || !fg.stable) {
    h.error =
        std::string("the weightless ") + (!fs.ok || !fs.stable ? "start" : "goal") + " is not a stable state";
    return h;
  }
  h.b_start = fs.tip;
  h.b_goal = fg.tip;
  if (line_density_kg_m == 0.0 || gravity_base.squaredNorm() == 0.0) {  // weightless: nothing to do
    h.ok = true;
    return h;
  }
  if (!(line_density_kg_m > 0.0) || !gravity_base.allFinite()) {
    h.error = "line density must be >= 0 (kg/m) and gravity finite (m/s²)";
    return h;
  }
  rod::ShootOptions so;
  so.forward.load = rod::weight(line_density_kg_m, gravity_base);
  const rod::ShootResult s = rod::continue_load(problem.wire, fs.tip, problem.start, so);
  const rod::ShootResult g = rod::continue_load(problem.wire, fg.tip, problem.goal, so);
  if (!s.converged || !s.stable || !g.converged || !g.stable) {
    const bool bad_start = !s.converged || !s.stable;
    const auto& e = bad_start ? s : g;
    h.error = std::string("no stable heavy-wire equilibrium at the ") + (bad_start ? "start" : "goal") +
              " pose" + (e.error.empty() ? std::string() : ": " + e.error);
    return h;
  }
  h.problem.start = s.a;
  h.problem.goal = g.a;
  h.ok = true;
  return h;
}

}  // namespace ftwire::planning
