/// The task controller in closed loop against in-process plants (rod::shoot from the previous
/// equilibrium): convergence, ε rule, step limits, path tracking, open loop, safety stops, bad input.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "ftwire/control/driver.hpp"
#include "ftwire/control/forward_model.hpp"
#include "ftwire/control/runner.hpp"
#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {
namespace {

const rod::WireParams kWire{};  // Nitinol 2 mm, L = 0.82 m

Vec6 from_hat(const Vec6& h) { return rod::denormalise(kWire, h); }
Vec6 from_hat(double t1, double t2, double t3, double f1, double f2, double f3) {
  return from_hat((Vec6() << t1, t2, t3, f1, f2, f3).finished());
}

bool stable_state(const rod::WireParams& p, const Vec6& a) {
  rod::ForwardOptions fo;
  fo.points = 2;
  fo.self_intersection = false;
  const auto fr = rod::forward(p, a, fo);
  return fr.ok && fr.stable && !fr.singular;
}

/// The first f̃1 (normalised, searched outwards in steps of 0.5 up to 80, negative side first)
/// at which the family state(f̃1) is unstable on kWire; 0 when none is.
template <class Family>
double first_unstable_load(const Family& state) {
  for (double sign : {-1.0, 1.0}) {
    for (double f = 0.0; f <= 80.0; f += 0.5) {
      if (!stable_state(kWire, state(sign * f))) return sign * f;
    }
  }
  return 0.0;
}

bool stable_line(const Vec6& a0, const Vec6& a1, int n = 21) {
  for (const Vec6& a : straight_line(a0, a1, n)) {
    if (!stable_state(kWire, a)) return false;
  }
  return true;
}

/// Deterministic uniform draws in [lo, hi] (std distributions are not portable across libraries).
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

struct Pair {
  Vec6 start, goal;
};

/// Random start/goal pairs (dimensionless box |τ̃| ≤ 2, |f̃| ≤ 8) whose straight line in A is stable.
std::vector<Pair> stable_pairs(int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Pair> out;
  auto draw = [&] {
    Vec6 h;
    for (int i = 0; i < 3; ++i) h(i) = uniform(rng, -2.0, 2.0);
    for (int i = 3; i < 6; ++i) h(i) = uniform(rng, -8.0, 8.0);
    return from_hat(h);
  };
  for (int tries = 0; tries < 2000 && static_cast<int>(out.size()) < count; ++tries) {
    Pair p{draw(), draw()};
    if (rod::distance(kWire, p.start, p.goal) < 1.0) continue;
    if (stable_line(p.start, p.goal)) out.push_back(p);
  }
  return out;
}

TEST(TaskController, ReachesTenRandomGoalsOnTheExactModel) {
  const auto pairs = stable_pairs(10, 20240601);
  ASSERT_EQ(pairs.size(), 10u);
  const ControllerConfig cfg;  // K = 0.2, ε = 0.02, 200 steps
  int max_steps = 0;
  double sum_steps = 0.0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ExactModelPlant plant(kWire, pairs[k].start);
    TaskController ctl(kWire, cfg);
    TaskSpec task;
    task.goal = pairs[k].goal;
    const TaskOutcome out = run_task(ctl, plant, task);
    ASSERT_TRUE(out.succeeded()) << "pair " << k << ": " << out.detail << " after " << out.steps << " steps";
    EXPECT_LT(out.error, cfg.tolerance) << k;
    EXPECT_LT(rod::distance(kWire, plant.wire_state(), pairs[k].goal), cfg.tolerance) << k;
    EXPECT_LE(out.steps, cfg.max_steps);
    EXPECT_TRUE(plant.stable()) << k;
    // Monotone once the limits stop binding: the error contracts by about (1 − K) per step.
    max_steps = std::max(max_steps, out.steps);
    sum_steps += out.steps;
  }
  RecordProperty("mean_steps", std::to_string(sum_steps / 10.0));
  RecordProperty("max_steps", std::to_string(max_steps));
  std::printf("[ measured ] exact model: mean %.1f steps, max %d steps to epsilon = 0.02\n", sum_steps / 10.0,
              max_steps);
}

TEST(TaskController, EpsilonRuleStopsAtTheFirstStateWithinTolerance) {
  const auto pairs = stable_pairs(1, 7);
  ASSERT_EQ(pairs.size(), 1u);
  ControllerConfig cfg;
  cfg.tolerance = 0.05;
  ExactModelPlant plant(kWire, pairs[0].start);
  TaskController ctl(kWire, cfg);
  TaskSpec task;
  task.goal = pairs[0].goal;
  const auto out = run_task(ctl, plant, task);
  ASSERT_TRUE(out.succeeded()) << out.detail;
  ASSERT_GE(out.decisions.size(), 2u);
  EXPECT_LT(out.decisions.back().error, 0.05);
  for (std::size_t i = 0; i + 1 < out.decisions.size(); ++i) EXPECT_GE(out.decisions[i].error, 0.05) << i;
  EXPECT_EQ(out.decisions.back().progress, 1.0);

  // Already within ε: success with no command at all.
  ExactModelPlant there(kWire, pairs[0].goal);
  TaskController ctl2(kWire, cfg);
  TaskSpec near = task;
  near.goal = pairs[0].goal + from_hat(0.01, 0, 0, 0, 0, 0);
  const auto out2 = run_task(ctl2, there, near);
  EXPECT_TRUE(out2.succeeded());
  EXPECT_EQ(out2.steps, 0);
  EXPECT_EQ(there.moves(), 0);

  // Budget: a 3-step budget cannot reach a distant goal; failure says so.
  ExactModelPlant plant3(kWire, pairs[0].start);
  TaskController ctl3(kWire, cfg);
  TaskSpec budget = task;
  budget.overrides.max_steps = 3;
  const auto out3 = run_task(ctl3, plant3, budget);
  EXPECT_EQ(out3.action, Action::kFailed);
  EXPECT_EQ(out3.reason, StopReason::kBudget);
  EXPECT_EQ(out3.steps, 3);
  EXPECT_EQ(out3.detail.rfind("budget:", 0), 0u) << out3.detail;
}

TEST(TaskController, StepLimitsAreHonouredExactlyAndTheCommandIsBTimesExpOfTheTwist) {
  const auto pairs = stable_pairs(1, 11);
  ASSERT_EQ(pairs.size(), 1u);
  ControllerConfig cfg;
  cfg.limits = {0.004, 0.02};
  cfg.gain = 0.5;
  cfg.max_steps = 400;
  ExactModelPlant plant(kWire, pairs[0].start);
  TaskController ctl(kWire, cfg);
  TaskSpec task;
  task.goal = pairs[0].goal;
  ASSERT_FALSE(ctl.start(task, plant.pose(), plant.sample()));
  int limited = 0;
  int steps = 0;
  while (true) {
    const Pose before = plant.pose();
    const Decision d = ctl.update(before, plant.sample());
    if (d.terminal()) {
      EXPECT_EQ(d.action, Action::kSucceeded) << d.reason_text();
      break;
    }
    ++steps;
    const double w = d.twist.head<3>().norm();
    const double v = d.twist.tail<3>().norm();
    EXPECT_LE(w, 0.02 * (1 + 1e-12)) << steps;
    EXPECT_LE(v, 0.004 * (1 + 1e-12)) << steps;
    if (d.scale < 1.0) {
      ++limited;
      EXPECT_NEAR(std::max(w / 0.02, v / 0.004), 1.0, 1e-12) << "a limited step sits on its limit";
    }
    // The commanded pose is b_i·exp(δb_i): its body twist from b_i is δb_i.
    EXPECT_NEAR((geometry::log_se3(before.inverse() * d.target) - d.twist).norm(), 0.0, 1e-12);
    ASSERT_TRUE(plant.move_to(d.target).ok);
  }
  EXPECT_GT(limited, 3) << "the test must exercise the limits";
}

TEST(TaskController, FeedbackCancelsAConstantArmPositioningError) {
  // The arm lands every command 5 mm and 1.5° off (a calibration error). Integrating the law on
  // the commanded poses, the feedback absorbs the offset: the goal is reached and the last
  // command differs from where the gripper is by exactly that error. (Integrating on the measured
  // pose instead would add the offset again at every step and settle ≈ J⁻¹·bias/K away.)
  const auto pairs = stable_pairs(3, 77);
  ASSERT_EQ(pairs.size(), 3u);
  ArmNoise bias;
  bias.bias << 0.026, 0.0, 0.0, 0.005, 0.0, 0.0;  // 1.5° about x, 5 mm along x (body)
  const ControllerConfig cfg;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    ExactModelPlant plant(kWire, pairs[k].start, bias);
    TaskController ctl(kWire, cfg);
    TaskSpec task;
    task.goal = pairs[k].goal;
    const TaskOutcome out = run_task(ctl, plant, task);
    ASSERT_TRUE(out.succeeded()) << "pair " << k << ": " << out.detail << " after " << out.steps << " steps";
    EXPECT_LT(rod::distance(kWire, plant.wire_state(), pairs[k].goal), cfg.tolerance) << k;
    ASSERT_GE(out.decisions.size(), 2u);
    const Pose last_command = out.decisions[out.decisions.size() - 2].target;
    EXPECT_LT((geometry::log_se3(last_command.inverse() * plant.pose()) - bias.bias).norm(), 1e-9) << k;
  }
}

TEST(TaskController, PathTrackingVisitsTheWaypointsInOrder) {
  // A bent path: start → via → goal, every leg stable, 5 waypoints per leg.
  const Vec6 start = from_hat(0.2, 1.0, -0.5, 1.0, 3.0, -2.0);
  const Vec6 via = from_hat(-0.5, 0.5, 0.5, -2.0, 4.0, 1.0);
  const Vec6 goal = from_hat(0.5, -0.5, 0.3, 1.0, -3.0, 2.0);
  ASSERT_TRUE(stable_line(start, via) && stable_line(via, goal));
  TaskSpec task;
  task.mode = Mode::kTrack;
  for (const auto& [a0, a1] : {std::pair{start, via}, std::pair{via, goal}}) {
    const auto leg = straight_line(a0, a1, 6);
    task.path.insert(task.path.end(), leg.begin() + 1, leg.end());
  }
  ASSERT_EQ(task.path.size(), 10u);
  ControllerConfig cfg;
  cfg.waypoint_tolerance = 0.3;
  ExactModelPlant plant(kWire, start);
  TaskController ctl(kWire, cfg);
  ASSERT_FALSE(ctl.start(task, plant.pose(), plant.sample()));
  std::vector<int> visited;
  double last_progress = 0.0;
  while (true) {
    const Vec6 a = plant.sample();
    const Decision d = ctl.update(plant.pose(), a);
    if (visited.empty() || d.waypoint != visited.back()) {
      if (!visited.empty()) {
        EXPECT_EQ(d.waypoint, visited.back() + 1) << "skipped a waypoint";
        // It advanced because it came within the waypoint tolerance of the previous one.
        EXPECT_LT(rod::distance(kWire, a, task.path[static_cast<std::size_t>(visited.back())]), 0.3);
      }
      visited.push_back(d.waypoint);
    }
    EXPECT_GE(d.progress, last_progress - 0.15);  // progress moves forward (per-leg restarts allowed)
    last_progress = d.progress;
    if (d.terminal()) {
      ASSERT_EQ(d.action, Action::kSucceeded) << d.reason_text();
      EXPECT_LT(d.error, cfg.tolerance);
      break;
    }
    ASSERT_TRUE(plant.move_to(d.target).ok);
  }
  ASSERT_EQ(visited.size(), task.path.size());
  for (std::size_t k = 0; k < visited.size(); ++k) EXPECT_EQ(visited[k], static_cast<int>(k));
  EXPECT_LT(rod::distance(kWire, plant.wire_state(), goal), cfg.tolerance);
}

TEST(TaskController, OpenLoopIsExactOnTheExactModelButNotOnAPerturbedPlantWhereClosedLoopIs) {
  const auto pairs = stable_pairs(3, 99);
  ASSERT_EQ(pairs.size(), 3u);
  // The real wire's stiffness differs from the model's by ±15 % (not uniformly: a uniform scale
  // would only scale a). A length error is left out: poses near full extension of the model's
  // wire would be unreachable for a shorter one, which ends the open loop with a driver error.
  rod::WireParams truth = kWire;
  truth.c = kWire.c.cwiseProduct(Vec3(1.15, 0.85, 1.15));
  const ControllerConfig cfg;
  for (const auto& pr : pairs) {
    TaskSpec open;
    open.mode = Mode::kOpenLoop;
    open.goal = pr.goal;
    {
      ExactModelPlant plant(kWire, pr.start);
      TaskController ctl(kWire, cfg);
      const auto out = run_task(ctl, plant, open);
      ASSERT_TRUE(out.succeeded()) << out.detail;
      EXPECT_EQ(out.steps, cfg.open_loop_points - 1);
      EXPECT_LT(rod::distance(kWire, plant.wire_state(), pr.goal), 1e-6) << "open loop on the exact model";
    }
    // The perturbed plant starts in the same wire state; only its Γ differs from the model's.
    double open_error = 0.0;
    {
      ExactModelPlant plant(truth, pr.start);
      TaskController ctl(kWire, cfg);
      const auto out = run_task(ctl, plant, open);
      // Either every pose is executed and the wire ends off the goal, or the perturbed wire's
      // branch ends on the way (a fold: the real wire would snap) — open loop cannot tell.
      if (!out.succeeded()) {
        EXPECT_TRUE(out.reason == StopReason::kDriver || out.reason == StopReason::kSnap) << out.detail;
      }
      open_error = rod::distance(kWire, plant.wire_state(), pr.goal);
      EXPECT_GT(open_error, 5 * cfg.tolerance) << "open loop cannot correct a model error";
    }
    {
      ExactModelPlant plant(truth, pr.start);
      TaskController ctl(kWire, cfg);
      TaskSpec closed;
      closed.goal = pr.goal;
      const auto out = run_task(ctl, plant, closed);
      ASSERT_TRUE(out.succeeded()) << out.detail;
      const double closed_error = rod::distance(kWire, plant.wire_state(), pr.goal);
      EXPECT_LT(closed_error, cfg.tolerance);
      std::printf("[ measured ] perturbed plant: open loop error %.3f, closed loop %.4f (%d steps)\n",
                  open_error, closed_error, out.steps);
    }
  }
}

TEST(TaskController, StopsBeforeAStepIntoABuckledConfiguration) {
  // Along f̃1 the straight column buckles (Euler); find the first unstable load on a slightly
  // bent family, start 8 below it and aim 20 beyond it.
  auto state = [](double f1) { return from_hat(0.0, 0.3, 0.0, f1, 0.5, 0.0); };
  const double f_unstable = first_unstable_load(state);
  ASSERT_NE(f_unstable, 0.0) << "no buckled configuration found";
  const double dir = f_unstable > 0 ? 1.0 : -1.0;
  const Vec6 start = state(f_unstable - dir * 8.0);
  const Vec6 goal = state(f_unstable + dir * 20.0);
  ASSERT_TRUE(stable_state(kWire, start));
  ASSERT_FALSE(stable_state(kWire, goal));
  for (const Prediction how : {Prediction::kLinear, Prediction::kShoot}) {
    ControllerConfig cfg;
    cfg.prediction = how;
    ExactModelPlant plant(kWire, start);
    TaskController ctl(kWire, cfg);
    TaskSpec task;
    task.goal = goal;
    bool always_stable = true;
    const auto out = run_task(ctl, plant, task, [&](const Decision&) { always_stable &= plant.stable(); });
    EXPECT_EQ(out.action, Action::kStopped) << out.detail;
    EXPECT_EQ(out.reason, StopReason::kUnstable) << out.detail;
    EXPECT_EQ(out.detail.rfind("unstable:", 0), 0u) << out.detail;
    EXPECT_TRUE(always_stable) << "the plant must never be driven into the unstable state";
    EXPECT_GE(out.steps, 1) << "the first steps are safe";
  }
  // Without the check the same task drives the plant across (it snaps): the check is what stops it.
  ControllerConfig off;
  off.check_stability = false;
  ExactModelPlant plant(kWire, start);
  TaskController ctl(kWire, off);
  TaskSpec task;
  task.goal = goal;
  const auto out = run_task(ctl, plant, task);
  EXPECT_NE(out.reason, StopReason::kUnstable);
  EXPECT_FALSE(out.succeeded());
}

TEST(TaskController, RecoversFromARestingStateTheModelCallsUnstable) {
  // The real wire (a stiffer plant) rests stably in a state the controller's model calls
  // unstable, as after a fault left the arm where the model is wrong. With stability_recovery,
  // steps that move the model's conjugate point away from the base are the way back: the task to
  // a stable goal succeeds; a goal deeper in is refused at the first step. Without, it stays.
  auto state = [](double f1) { return from_hat(0.0, 0.3, 0.0, f1, 0.5, 0.0); };
  const double f_unstable = first_unstable_load(state);
  ASSERT_NE(f_unstable, 0.0) << "no buckled configuration found";
  const double dir = f_unstable > 0 ? 1.0 : -1.0;
  const Vec6 resting = state(f_unstable + dir * 4.0);
  const Vec6 deeper = state(f_unstable + dir * 12.0);
  const Vec6 stable_goal = state(f_unstable - dir * 8.0);
  rod::WireParams truth = kWire;
  for (const double k : {1.3, 1.6, 2.0, 2.5, 3.0}) {
    truth.c = kWire.c * k;
    if (stable_state(truth, resting)) break;
  }
  ASSERT_TRUE(stable_state(truth, resting)) << "no stiffer plant holds the resting state";
  const auto conjugate = [](const Vec6& a) {
    const ModelPoint m = evaluate_model(kWire, {}, a, true, true);
    EXPECT_TRUE(m.ok) << m.error;
    return m.stable ? INFINITY : m.conjugate_t;
  };
  ASSERT_TRUE(std::isfinite(conjugate(resting)));
  ASSERT_LT(conjugate(deeper), conjugate(resting)) << "deeper in: the conjugate point nearer the base";
  ASSERT_FALSE(std::isfinite(conjugate(stable_goal)));
  for (const Prediction how : {Prediction::kLinear, Prediction::kShoot}) {
    ControllerConfig cfg;
    cfg.prediction = how;
    {
      // Off by default: the arm stays, and the reason says why.
      ExactModelPlant plant(truth, resting);
      TaskController ctl(kWire, cfg);
      TaskSpec task;
      task.goal = stable_goal;
      const auto out = run_task(ctl, plant, task);
      EXPECT_EQ(out.reason, StopReason::kUnstable) << out.detail;
      EXPECT_EQ(out.steps, 0);
      EXPECT_NE(out.detail.find("the measured state too"), std::string::npos) << out.detail;
      EXPECT_NE(out.detail.find("stability_recovery"), std::string::npos) << out.detail;
    }
    cfg.stability_recovery = true;
    {
      ExactModelPlant plant(truth, resting);
      TaskController ctl(kWire, cfg);
      TaskSpec task;
      task.goal = stable_goal;
      const auto out = run_task(ctl, plant, task);
      EXPECT_TRUE(out.succeeded()) << to_string(out.reason) << ": " << out.detail;
      EXPECT_FALSE(std::isfinite(conjugate(plant.wire_state()))) << "ends in the model's stable region";
    }
    {
      ExactModelPlant plant(truth, resting);
      TaskController ctl(kWire, cfg);
      TaskSpec task;
      task.goal = deeper;
      const auto out = run_task(ctl, plant, task);
      EXPECT_EQ(out.reason, StopReason::kUnstable) << out.detail;
      EXPECT_EQ(out.steps, 0) << "no step deeper into the unstable region";
    }
  }
}

TEST(TaskController, WorkspaceBoxStopsTheStepThatWouldLeaveIt) {
  const auto pairs = stable_pairs(1, 5);
  ASSERT_EQ(pairs.size(), 1u);
  const Pose b0 = rod::forward(kWire, pairs[0].start).tip;
  const Pose bg = rod::forward(kWire, pairs[0].goal).tip;
  const Vec3 d = bg.translation() - b0.translation();
  int axis = 0;
  d.cwiseAbs().maxCoeff(&axis);
  ASSERT_GT(std::abs(d(axis)), 0.02);
  ControllerConfig cfg;
  const double wall = b0.translation()(axis) + 0.5 * d(axis);
  if (d(axis) > 0) {
    cfg.workspace.max(axis) = wall;
  } else {
    cfg.workspace.min(axis) = wall;
  }
  ExactModelPlant plant(kWire, pairs[0].start);
  TaskController ctl(kWire, cfg);
  TaskSpec task;
  task.goal = pairs[0].goal;
  const auto out = run_task(ctl, plant, task);
  EXPECT_EQ(out.action, Action::kStopped);
  EXPECT_EQ(out.reason, StopReason::kWorkspace) << out.detail;
  EXPECT_NE(out.detail.find("outside"), std::string::npos) << out.detail;
  const double x = plant.pose().translation()(axis);
  EXPECT_TRUE(d(axis) > 0 ? x <= wall : x >= wall) << "the gripper stayed inside the box";
  EXPECT_GE(out.steps, 1);
}

TEST(TaskController, ReachShortensTheStepThatWouldPullTheWireTautAndStopsThere) {
  // A goal whose gripper pose lies farther from the base than max_reach·L: the controller walks
  // up to the reach, never past it, and stops there with a reason instead of commanding a pose
  // the wire does not allow.
  const auto pairs = stable_pairs(40, 7);
  const Pair* pick = nullptr;
  double d0 = 0.0;
  double dg = 0.0;
  for (const Pair& p : pairs) {
    d0 = rod::forward(kWire, p.start).tip.translation().norm();
    dg = rod::forward(kWire, p.goal).tip.translation().norm();
    if (dg - d0 > 0.1) {
      pick = &p;
      break;
    }
  }
  ASSERT_NE(pick, nullptr) << "no pair whose goal lies 0.1 m farther out than its start";
  ControllerConfig cfg;
  const double reach_m = 0.5 * (d0 + dg);
  cfg.max_reach = reach_m / kWire.L;
  ExactModelPlant plant(kWire, pick->start);
  TaskController ctl(kWire, cfg);
  TaskSpec task;
  task.goal = pick->goal;
  double farthest = 0.0;
  const auto out = run_task(ctl, plant, task, [&](const Decision& d) {
    if (d.action != Action::kMove) return;
    farthest = std::max(farthest, d.target.translation().norm());
  });
  EXPECT_FALSE(out.succeeded());
  EXPECT_LE(farthest, reach_m + 1e-12) << "a command past the reach went out";
  EXPECT_GT(farthest, reach_m - 1e-6) << "the steps were refused, not shortened to the reach";
  EXPECT_TRUE(out.reason == StopReason::kWorkspace || out.reason == StopReason::kBudget) << out.detail;
  if (out.reason == StopReason::kWorkspace) {
    EXPECT_NE(out.detail.find("beyond reach"), std::string::npos) << out.detail;
  }
  // The same goal without the reach bound is reached: the bound, not the goal, stopped it.
  ControllerConfig free_cfg;
  free_cfg.max_reach = 1.0;
  ExactModelPlant plant2(kWire, pick->start);
  TaskController ctl2(kWire, free_cfg);
  const auto out2 = run_task(ctl2, plant2, task);
  EXPECT_TRUE(out2.succeeded()) << out2.detail;
  // An open-loop pose beyond the reach is refused, not sent.
  TaskSpec open = task;
  open.mode = Mode::kOpenLoop;
  ExactModelPlant plant3(kWire, pick->start);
  TaskController ctl3(kWire, cfg);
  const auto out3 = run_task(ctl3, plant3, open);
  EXPECT_EQ(out3.reason, StopReason::kWorkspace) << out3.detail;
  EXPECT_NE(out3.detail.find("beyond reach"), std::string::npos) << out3.detail;
  EXPECT_LE(plant3.pose().translation().norm(), reach_m + 1e-12);
}

TEST(TaskController, BadInputsAreRefusedWithAClearError) {
  const Vec6 a0 = from_hat(0.2, 1.0, -0.5, 1.0, 3.0, -2.0);
  ExactModelPlant plant(kWire, a0);
  TaskController ctl(kWire, ControllerConfig{});
  TaskSpec nan_goal;
  nan_goal.goal = Vec6::Constant(NAN);
  auto e = ctl.start(nan_goal, plant.pose(), a0);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("goal wrench is not finite"), std::string::npos) << *e;
  EXPECT_FALSE(ctl.active());

  TaskSpec zero_gain;
  zero_gain.goal = a0;
  zero_gain.overrides.gain = 0.0;
  e = ctl.start(zero_gain, plant.pose(), a0);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("gain"), std::string::npos) << *e;
  zero_gain.overrides.gain = -0.3;
  EXPECT_TRUE(ctl.start(zero_gain, plant.pose(), a0));

  TaskSpec empty_path;
  empty_path.mode = Mode::kTrack;
  e = ctl.start(empty_path, plant.pose(), a0);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("waypoint"), std::string::npos) << *e;

  TaskSpec nan_waypoint;
  nan_waypoint.mode = Mode::kTrack;
  nan_waypoint.path = {a0, Vec6::Constant(NAN)};
  e = ctl.start(nan_waypoint, plant.pose(), a0);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("waypoint 1"), std::string::npos) << *e;

  ControllerConfig bad;
  bad.gain = -1.0;
  ASSERT_TRUE(bad.validate());
  EXPECT_NE(bad.validate()->find("gain"), std::string::npos);
  for (double reach : {0.0, -0.5, 1.5, static_cast<double>(NAN)}) {
    ControllerConfig r;
    r.max_reach = reach;
    ASSERT_TRUE(r.validate()) << reach;
    EXPECT_NE(r.validate()->find("max reach"), std::string::npos) << *r.validate();
  }
  TaskController bad_ctl(kWire, bad);
  TaskSpec ok_task;
  ok_task.goal = a0;
  const auto out = run_task(bad_ctl, plant, ok_task);
  EXPECT_EQ(out.action, Action::kFailed);
  EXPECT_EQ(out.reason, StopReason::kBadInput);
  EXPECT_NE(out.detail.find("gain K must be in (0, 2)"), std::string::npos) << out.detail;
  EXPECT_EQ(plant.moves(), 0);

  ControllerConfig zero_limit;
  zero_limit.limits.max_translation = 0.0;
  EXPECT_TRUE(zero_limit.validate());
  ControllerConfig box;
  box.workspace.min.x() = 2.0;
  EXPECT_TRUE(box.validate());

  rod::WireParams bad_wire = kWire;
  bad_wire.c(1) = 0.0;
  TaskController bad_model(bad_wire, ControllerConfig{});
  EXPECT_TRUE(bad_model.start(ok_task, plant.pose(), a0));

  // Non-finite feedback in the middle of a task is a failure, not a step.
  ASSERT_FALSE(ctl.start(ok_task, plant.pose(), a0 + from_hat(0.5, 0, 0, 0, 0, 0)));
  const Decision d = ctl.update(plant.pose(), Vec6::Constant(NAN));
  EXPECT_EQ(d.action, Action::kFailed);
  EXPECT_EQ(d.reason, StopReason::kModel);
}

TEST(TaskController, PlantDriverIsADriver) {
  const Vec6 a0 = from_hat(0.2, 1.0, -0.5, 1.0, 3.0, -2.0);
  ExactModelPlant plant(kWire, a0);
  PlantDriver driver(plant);
  Driver& d = driver;
  const Pose target = next_pose(plant.pose(), (Vec6() << 0, 0, 0.01, 0.002, 0, 0).finished());
  ASSERT_TRUE(d.send(target, 42));
  ASSERT_TRUE(d.state());
  EXPECT_EQ(d.state()->last_command_id, 42u);
  EXPECT_FALSE(d.state()->moving);
  EXPECT_NEAR((d.state()->b.matrix() - target.matrix()).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace ftwire::control
