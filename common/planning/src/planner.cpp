#include "ftwire/planning/planner.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <cmath>
#include <optional>

#include "ftwire/planning/motion_validator.hpp"
#include "ftwire/planning/planner_factory.hpp"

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

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(si), target(si);
    space->set_wrench(start.get(), req.start);
    space->set_wrench(target.get(), goal.a);
    pdef->addStartState(start);
    auto goal_state = std::make_shared<ob::GoalState>(si);
    goal_state->setState(target);
    goal_state->setThreshold(config.goal_tolerance);
    pdef->setGoal(goal_state);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    planner->setProblemDefinition(pdef);
    planner->setup();

    // Stop at the time limit, or refine_time after the first exact solution.
    // RRT* and BIT* report solutions through the intermediate-solution callback (they add the
    // path to the problem definition only when solve() returns).
    std::optional<Clock::time_point> first;
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
          if (!first) first = Clock::now();
        });
    const double refine = is_optimising(r.planner) ? config.refine_time : 0.0;
    ob::PlannerTerminationCondition refined([&]() {
      if (!first && pdef->hasExactSolution()) first = Clock::now();
      return first && seconds_since(*first) >= refine;
    });
    const auto ptc = ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(limit), refined);
    const auto ts = Clock::now();
    planner->solve(ptc);
    r.planning_time = seconds_since(ts);
    if (!pdef->hasExactSolution()) {
      char buf[160];
      std::snprintf(buf, sizeof buf,
                    "no valid path found within %.2f s (goal unreachable or time limit too short)", limit);
      return fail(r, PlanStatus::kTimeout, buf, t0);
    }
    og::PathGeometric path(*pdef->getSolutionPath()->as<og::PathGeometric>());
    if (config.simplify) {
      og::PathSimplifier simplifier(si, pdef->getGoal());
      simplifier.simplify(path, config.simplify_time);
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
        Validity v = checker->check(a);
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
    r.status = PlanStatus::kSuccess;
    r.total_time = seconds_since(t0);
    r.validity_checks = checker->checks();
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
