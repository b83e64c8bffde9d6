#include "ftwire/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ftwire/control/step_limits.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {
namespace {
double clamp01(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; }
}  // namespace

const char* to_string(Action a) {
  switch (a) {
    case Action::kMove:
      return "move";
    case Action::kMeasure:
      return "measure";
    case Action::kSucceeded:
      return "succeeded";
    case Action::kStopped:
      return "stopped";
    case Action::kFailed:
      return "failed";
  }
  return "?";
}

std::string Decision::reason_text() const {
  if (reason == StopReason::kNone) return {};
  return Verdict{reason, detail}.text();
}

TaskController::TaskController(rod::WireParams model, ControllerConfig config)
    : model_(std::move(model)), base_(config), effective_(config) {}

std::optional<std::string> TaskController::start(const TaskSpec& task, const Pose& b0, const Vec6& a0) {
  active_ = false;
  if (auto e = model_.validate()) return "model parameters: " + *e;
  if (auto e = validate(task, base_)) return *e;
  if (!b0.matrix().allFinite()) return "start pose is not finite";
  if (!a0.allFinite()) return "start wire state is not finite";
  effective_ = apply(base_, task.overrides);
  task_ = task;
  steps_ = 0;
  waypoint_ = 0;
  commanded_ = b0;
  requested_samples_ = effective_.samples;
  initial_error_ = rod::distance(model_, task.final_goal(), a0);
  waypoint_initial_error_ =
      task.mode == Mode::kTrack ? rod::distance(model_, task.path.front(), a0) : initial_error_;
  open_loop_ = {};
  if (task.mode == Mode::kOpenLoop) {
    std::vector<Vec6> states = task.path;
    if (states.empty()) {
      states = straight_line(a0, task.goal, effective_.open_loop_points);
      states.erase(states.begin());  // the start itself: the gripper is there already
    }
    open_loop_ = plan_open_loop(model_, b0, a0, states, effective_.check_stability, effective_.loading);
    if (!open_loop_.ok) return "open loop: " + open_loop_.error;
  }
  last_ = Decision{};
  active_ = true;
  return std::nullopt;
}

Decision TaskController::finish(Decision d) {
  active_ = false;
  last_ = d;
  return d;
}

Decision TaskController::update(const Pose& b, const Vec6& a_avg, const std::optional<Mat6>& a_cov) {
  if (!active_) return last_;
  return task_.mode == Mode::kOpenLoop ? update_open(b, a_avg) : update_closed(b, a_avg, a_cov);
}

double TaskController::sigma_along(const Vec6& a, const Vec6& a_t, const std::optional<Mat6>& a_cov) const {
  if (!a_cov || !a_cov->allFinite() || effective_.resolution_z <= 0.0) return 0.0;
  const Vec6 s = rod::normalise(model_, Vec6::Ones());
  const Vec6 e = s.cwiseProduct(a_t - a);
  const double n = e.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return 0.0;
  const Vec6 u = e / n;
  const double var = u.dot(s.asDiagonal() * (*a_cov) * s.asDiagonal() * u);
  return std::isfinite(var) && var > 0.0 ? std::sqrt(var) : 0.0;
}

Decision TaskController::update_closed(const Pose& b, const Vec6& a, const std::optional<Mat6>& a_cov) {
  Decision d;
  d.step = steps_;
  d.tolerance = effective_.tolerance;
  if (!a.allFinite() || !b.matrix().allFinite()) {
    d.action = Action::kFailed;
    d.reason = StopReason::kModel;
    d.detail = !a.allFinite() ? "averaged wire state is not finite" : "gripper pose is not finite";
    d.error = NAN;
    return finish(d);
  }
  const Vec6 goal = task_.final_goal();
  d.error = rod::distance(model_, goal, a);
  d.resolution = sigma_along(a, goal, a_cov);
  d.tolerance = std::max(effective_.tolerance, effective_.resolution_z * d.resolution);
  const std::size_t n = task_.mode == Mode::kTrack ? task_.path.size() : 1;
  Vec6 target = goal;
  if (task_.mode == Mode::kTrack) {
    while (waypoint_ + 1 < n &&
           rod::distance(model_, task_.path[waypoint_], a) <
               std::max(effective_.waypoint_tolerance,
                        effective_.resolution_z * sigma_along(a, task_.path[waypoint_], a_cov))) {
      ++waypoint_;
      waypoint_initial_error_ = rod::distance(model_, task_.path[waypoint_], a);
    }
    target = task_.path[waypoint_];
  }
  d.waypoint = static_cast<int>(waypoint_);
  d.waypoint_error = rod::distance(model_, target, a);
  const double within =
      waypoint_initial_error_ > 0.0 ? 1.0 - d.waypoint_error / waypoint_initial_error_ : 1.0;
  d.progress = (static_cast<double>(waypoint_) + clamp01(within)) / static_cast<double>(n);
  const bool last_waypoint = waypoint_ + 1 >= n;
  const bool refine = effective_.refine_samples > effective_.samples;
  if (last_waypoint && d.error < d.tolerance && d.error >= effective_.tolerance && refine &&
      requested_samples_ < effective_.refine_samples) {
    // Within what this feedback resolves, not within ε: look longer before calling it reached.
    d.action = Action::kMeasure;
    d.samples = requested_samples_ = effective_.refine_samples;
    d.target = commanded_;
    last_ = d;
    return d;
  }
  if (last_waypoint && d.error < d.tolerance) {
    d.action = Action::kSucceeded;
    d.progress = 1.0;
    char buf[160];
    std::snprintf(buf, sizeof buf, "error %.4g < tolerance %.4g (feedback resolution %.4g)", d.error,
                  d.tolerance, d.resolution);
    d.detail = buf;
    return finish(d);
  }
  if (steps_ >= effective_.max_steps) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "step budget of %d steps used up, error %.4g >= tolerance %.4g (feedback resolution %.4g)",
                  effective_.max_steps, d.error, d.tolerance, d.resolution);
    d.action = Action::kFailed;
    d.reason = StopReason::kBudget;
    d.detail = buf;
    return finish(d);
  }
  // Chase only the part of the error the feedback resolves: shrink a_t − ã by the resolution.
  const double to_target = rod::distance(model_, target, a);
  const double shrink = sigma_along(a, target, a_cov);
  const double keep = to_target > 0.0 ? std::max(0.0, 1.0 - shrink / to_target) : 0.0;
  const Vec6 resolved = a + keep * (target - a);
  Step s = compute_step(model_, a, resolved, effective_.gain, effective_.limits, effective_.loading);
  if (!s.ok) {
    d.action = Action::kFailed;
    d.reason = StopReason::kModel;
    d.detail = s.error;
    return finish(d);
  }
  const double reach_m = effective_.max_reach * model_.L;
  const double r = reach_scale(commanded_, s.twist, reach_m);
  if (r < kMinReachStep) {
    // The unshortened step's target states the refusal; the fraction that fits says why it stops.
    const Verdict far = check_reach(reach_m, next_pose(commanded_, s.twist));
    char tail[64];
    std::snprintf(tail, sizeof tail, "; %.2g of the step stays within", r);
    d.action = Action::kStopped;
    d.reason = StopReason::kWorkspace;
    d.detail = (far.ok() ? std::string("beyond reach") : far.detail) + tail;
    return finish(d);
  }
  if (r < 1.0) s = shortened(s, r);
  d.twist = s.twist;
  d.scale = s.scale;
  d.target = next_pose(commanded_, s.twist);
  Verdict v = check_workspace(effective_.workspace, d.target);
  if (v.ok() && effective_.check_stability)
    v = check_predicted_stability(model_, s, effective_.prediction, effective_.loading,
                                  effective_.stability_recovery);
  if (!v.ok()) {
    d.action = Action::kStopped;
    d.reason = v.reason;
    d.detail = v.detail;
    return finish(d);
  }
  ++steps_;
  d.step = steps_;
  d.action = Action::kMove;
  d.samples = requested_samples_ =
      refine && d.error < 3.0 * d.tolerance ? effective_.refine_samples : effective_.samples;
  commanded_ = d.target;
  last_ = d;
  return d;
}

Decision TaskController::update_open(const Pose& b, const Vec6& a) {
  Decision d;
  d.step = steps_;
  d.error = a.allFinite() ? rod::distance(model_, task_.final_goal(), a) : NAN;
  const std::size_t n = open_loop_.poses.size();
  d.waypoint = static_cast<int>(std::min(waypoint_, n == 0 ? 0 : n - 1));
  d.progress = n == 0 ? 1.0 : static_cast<double>(waypoint_) / static_cast<double>(n);
  if (waypoint_ >= n) {
    d.action = Action::kSucceeded;
    d.progress = 1.0;
    d.target = b;
    return finish(d);
  }
  if (steps_ >= effective_.max_steps) {
    d.action = Action::kFailed;
    d.reason = StopReason::kBudget;
    d.detail = "step budget of " + std::to_string(effective_.max_steps) + " steps is shorter than the " +
               std::to_string(n) + " open-loop poses";
    return finish(d);
  }
  d.target = open_loop_.poses[waypoint_];
  Verdict v = check_workspace(effective_.workspace, d.target);
  if (v.ok()) v = check_reach(effective_.max_reach * model_.L, d.target);
  if (!v.ok()) {
    d.action = Action::kStopped;
    d.reason = v.reason;
    d.detail = v.detail;
    return finish(d);
  }
  ++waypoint_;
  ++steps_;
  d.step = steps_;
  d.action = Action::kMove;
  last_ = d;
  return d;
}

}  // namespace ftwire::control
