#include "ftwire/planning/planner.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>

#include "ftwire/planning/motion_validator.hpp"
#include "ftwire/planning/planner_factory.hpp"
#include "seeded_rrtstar.hpp"

namespace ftwire::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSuccess:
      return "success";
    case PlanStatus::kBadRequest:
      return "bad request";
    case PlanStatus::kInvalidStart:
      return "invalid start";
    case PlanStatus::kInvalidGoal:
      return "invalid goal";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInternalError:
      return "internal error";
  }
  return "?";
}

namespace {
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
std::string timeout_reason(double limit) {
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "no valid path found within %.2f s (goal unreachable or time limit too short)", limit);
  return buf;
}
}  // namespace

struct WirePlanner::Impl {
  PlannerConfig config;
  std::shared_ptr<const WireModel> model;
  std::shared_ptr<const ShapeEncoder> encoder;
  std::shared_ptr<WireStateSpace> space;
  ob::SpaceInformationPtr si;
  std::shared_ptr<WireValidityChecker> checker;

  Impl(std::shared_ptr<const WireModel> m, const collision::Scene& scene, const PlannerConfig& c,
       std::shared_ptr<const ShapeEncoder> e)
      : config(c), model(std::move(m)), encoder(std::move(e)) {
    if (!model) throw std::invalid_argument("WirePlanner: no wire model");
    if (auto err = config.validate()) throw std::invalid_argument("WirePlanner: " + *err);
    if (config.quiet_ompl) ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    seed_ompl(config.seed);  // before this planner creates any OMPL RNG (see config.hpp)
    space = std::make_shared<WireStateSpace>(model, config);
    si = std::make_shared<ob::SpaceInformation>(space);
    checker = std::make_shared<WireValidityChecker>(si, space, scene, config);
    si->setStateValidityChecker(checker);
    si->setMotionValidator(std::make_shared<WireMotionValidator>(si));
    si->setup();
  }

  PlanResult fail(PlanResult r, PlanStatus s, std::string reason, Clock::time_point t0) const {
    r.status = s;
    r.reason = std::move(reason);
    r.total_time = seconds_since(t0);
    r.validity_checks = checker->checks();
    r.model_evaluations = checker->evaluations();
    return r;
  }

  PlanResult plan(const PlanRequest& req) {
    const auto t0 = Clock::now();
    checker->reset_checks();
    PlanResult r;
    r.planner = req.planner.empty() ? config.planner : req.planner;
    const double limit = req.time_limit > 0.0 ? req.time_limit : config.time_limit;
    ob::PlannerPtr planner;
    try {
      planner = make_planner(r.planner, si, config);
    } catch (const std::invalid_argument& e) {
      return fail(r, PlanStatus::kBadRequest, e.what(), t0);
    }
    // Validate start and goal before planning: an invalid goal fails at once with its reason.
    const Validity vs = checker->check(req.start);
    if (!vs.valid()) return fail(r, PlanStatus::kInvalidStart, "start " + vs.message(), t0);
    const ResolvedGoal goal = resolve_goal(req.goal, *model, encoder.get());
    if (!goal.ok) return fail(r, PlanStatus::kInvalidGoal, goal.error, t0);
    r.goal_a = goal.a;
    r.goal_source = goal.source;
    const Validity vg = checker->check(goal.a);
    if (!vg.valid()) return fail(r, PlanStatus::kInvalidGoal, "goal " + vg.message(), t0);

    ob::ScopedState<> start(si), target(si);
    space->set_wrench(start.get(), req.start);
    space->set_wrench(target.get(), goal.a);
    auto make_pdef = [&] {
      auto pdef = std::make_shared<ob::ProblemDefinition>(si);
      pdef->addStartState(start);
      auto goal_state = std::make_shared<ob::GoalState>(si);
      goal_state->setState(target);
      goal_state->setThreshold(config.goal_tolerance);
      pdef->setGoal(goal_state);
      pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
      return pdef;
    };
    const auto ts = Clock::now();
    const auto deadline =
        ts + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(limit));
    auto remaining = [&] { return std::chrono::duration<double>(deadline - Clock::now()).count(); };
    auto pdef = make_pdef();
    const bool seeded = r.planner == "RRTstar" && config.seed_rrtstar;
    if (seeded) {
      // Phase 1: RRTConnect to the first feasible path (bidirectional: it threads the narrow
      // passage from both sides). Phase 2 below: RRT* seeded with that path.
      const auto connect = make_planner("RRTConnect", si, config);
      connect->setProblemDefinition(pdef);
      connect->setup();
      connect->solve(ob::timedPlannerTerminationCondition(limit));
      if (!pdef->hasExactSolution()) {
        r.planning_time = seconds_since(ts);
        return fail(r, PlanStatus::kTimeout, timeout_reason(limit), t0);
      }
      const og::PathGeometric feasible(*pdef->getSolutionPath()->as<og::PathGeometric>());
      pdef = make_pdef();
      auto star = std::make_shared<detail::SeededRRTstar>(si);
      star->setRange(config.range);
      star->setGoalBias(config.goal_bias);
      star->setInformedSampling(config.informed_sampling);
      star->setProblemDefinition(pdef);
      star->setup();
      if (!star->seed(feasible)) {
        return fail(r, PlanStatus::kInternalError, "RRTConnect's path could not seed RRT*", t0);
      }
      planner = star;
    } else {
      planner->setProblemDefinition(pdef);
      planner->setup();
    }

    // Stop at the time limit, or refine_time after the first exact solution (seeded RRT*: after
    // the seed). RRT* and BIT* report solutions through the intermediate-solution callback (they
    // add the path to the problem definition only when solve() returns).
    std::optional<Clock::time_point> first;
    if (seeded) first = Clock::now();
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
          if (!first) first = Clock::now();
        });
    const double refine = is_optimising(r.planner) ? config.refine_time : 0.0;
    ob::PlannerTerminationCondition refined([&]() {
      if (!first && pdef->hasExactSolution()) first = Clock::now();
      return first && seconds_since(*first) >= refine;
    });
    const auto ptc = ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(std::max(0.0, remaining())), refined);
    planner->solve(ptc);
    r.planning_time = seconds_since(ts);
    if (!pdef->hasExactSolution()) return fail(r, PlanStatus::kTimeout, timeout_reason(limit), t0);
    const auto tp = Clock::now();
    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    if (config.simplify) {
      // Bounded shortcutting (path length only decreases): small batches of vertex removal and
      // segment shortcuts, re-checking the budget between batches. OMPL's simplify() runs a full
      // pass "at least once" (B-spline smoothing + checkAndRepair included), which took 1–3 s
      // on the narrow passage regardless of its time budget.
      og::PathSimplifier simplifier(si);
      const auto te = Clock::now();
      int idle = 0;
      while (seconds_since(te) < config.simplify_time && idle < 3) {
        const double before = path.length();
        simplifier.reduceVertices(path, 8);
        simplifier.shortcutPath(path, 8, 4);
        idle = path.length() < before * (1.0 - 1e-3) ? 0 : idle + 1;
      }
      simplifier.collapseCloseVertices(path, 8);
    }
    // Waypoints: every motion-validator check point (all validated), or N uniform ones
    // re-validated below (falling back to the dense path if one fails).
    og::PathGeometric dense(path);
    dense.interpolate();
    if (config.waypoints >= 2) path.interpolate(static_cast<unsigned>(config.waypoints));
    auto build = [&](const og::PathGeometric& p, std::vector<Waypoint>& out) {
      out.clear();
      for (std::size_t k = 0; k < p.getStateCount(); ++k) {
        const Vec6 a = space->wrench(p.getState(k));
        Validity v = checker->check_state(p.getState(k));
        if (!v.valid()) return k;
        Waypoint w;
        w.a = a;
        w.b = v.sample.tip;
        w.clearance = checker->clearance_of(v.sample);
        w.shape = std::move(v.sample.points);
        out.push_back(std::move(w));
      }
      return p.getStateCount();
    };
    const og::PathGeometric& chosen = config.waypoints >= 2 ? path : dense;
    if (build(chosen, r.waypoints) != chosen.getStateCount()) {
      const std::size_t bad = build(dense, r.waypoints);
      if (bad != dense.getStateCount()) {
        return fail(r, PlanStatus::kInternalError,
                    "waypoint " + std::to_string(bad) + " of the planned path failed re-validation", t0);
      }
    }
    r.path_length = dense.length();
    r.postprocess_time = seconds_since(tp);
    r.status = PlanStatus::kSuccess;
    r.total_time = seconds_since(t0);
    r.validity_checks = checker->checks();
    r.model_evaluations = checker->evaluations();
    return r;
  }
};

WirePlanner::WirePlanner(std::shared_ptr<const WireModel> model, const collision::Scene& scene,
                         const PlannerConfig& config, std::shared_ptr<const ShapeEncoder> encoder)
    : impl_(std::make_unique<Impl>(std::move(model), scene, config, std::move(encoder))) {}
WirePlanner::~WirePlanner() = default;

PlanResult WirePlanner::plan(const PlanRequest& request) { return impl_->plan(request); }
Validity WirePlanner::check(const Vec6& a) const { return impl_->checker->check(a); }
const PlannerConfig& WirePlanner::config() const { return impl_->config; }

}  // namespace ftwire::planning
