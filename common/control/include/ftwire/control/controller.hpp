#pragma once
/// @file The task controller: one task (goal reach, path tracking or open loop) as a state
/// machine without I/O. Each update() takes the current gripper pose b_i and the averaged wire
/// state ã_i and returns the next command or the end of the task, with progress and the error
/// in A. Safety checks on the step (workspace, predicted stability) run inside; the events
/// (collision, snap, stale, stop) are the caller's, see safety.hpp.
#include <optional>
#include <string>
#include <vector>

#include "ftwire/control/control_law.hpp"
#include "ftwire/control/open_loop.hpp"
#include "ftwire/control/safety.hpp"
#include "ftwire/control/task.hpp"

namespace ftwire::control {

enum class Action {
  kMove,  ///< send `target`, wait for the arm to settle, average feedback, update() again
  /// Hold still (no command) and average `samples` more before update() again: the error is
  /// within what this feedback resolves but above ε, and a longer average may tell it apart.
  kMeasure,
  kSucceeded,  ///< closed loop: ‖a_g − ã‖ < ε; open loop: every pose executed
  kStopped,    ///< safety stop (reason): hold the current pose
  kFailed,     ///< budget used up or model failure (reason): hold the current pose
};
const char* to_string(Action a);

struct Decision {
  Action action = Action::kFailed;
  Pose target = Pose::Identity();  ///< kMove: b_{i+1}, base wire frame (m)
  StopReason reason = StopReason::kNone;
  std::string detail;           ///< one line (the reason's detail; kSucceeded: the precision)
  double error = 0.0;           ///< ‖a_g − ã‖, normalised A metric, final goal
  double waypoint_error = 0.0;  ///< ‖w_k − ã‖ to the current waypoint (= error for kGoal)
  int step = 0;                 ///< commands issued so far, this one included
  int waypoint = 0;             ///< current waypoint index (kTrack), pose index (kOpenLoop)
  double progress = 0.0;        ///< 0..1
  double tolerance = 0.0;       ///< stop tolerance used, max(ε, z·resolution) (normalised)
  double resolution = 0.0;      ///< σ of the feedback along the error a_g − ã (normalised)
  int samples = 0;              ///< kMove, kMeasure: samples to average next (refine_samples near the goal)
  Vec6 twist = Vec6::Zero();    ///< kMove (closed loop): δb_i after limits (rad, m)
  double scale = 1.0;           ///< kMove (closed loop): limit scale applied

  /// "<keyword>: <detail>" for a stop or failure, empty otherwise.
  [[nodiscard]] std::string reason_text() const;
  [[nodiscard]] bool terminal() const { return action != Action::kMove && action != Action::kMeasure; }
};

class TaskController {
 public:
  /// `model`: the wire parameters η of the controller's forward model.
  TaskController(rod::WireParams model, ControllerConfig config);

  /// Starts a task from pose b0 (base wire frame) and averaged wire state a0. Returns one line
  /// if the task, the configuration or the model is invalid (then no task is active).
  [[nodiscard]] std::optional<std::string> start(const TaskSpec& task, const Pose& b0, const Vec6& a0);
  /// Next decision from the measured pose b (base wire frame; checked, not integrated) and the
  /// averaged feedback ã_i. Closed loop: b_{i+1} = b_i·exp(δb_i) runs on the sequence of
  /// COMMANDED poses, b_0 the measured start pose — the arm's positioning error is then corrected
  /// by the feedback (integral action on the wire state) instead of being added again at every
  /// step, as integrating on the measured pose would (a random walk of the arm's errors). After a
  /// terminal decision the task is over (active() false) and update() repeats that decision.
  /// `a_cov`: covariance of a_avg, (N·m, N)² (nothing = unknown: the plain tolerance ε
  /// applies); see ControllerConfig::resolution_z.
  Decision update(const Pose& b, const Vec6& a_avg, const std::optional<Mat6>& a_cov = std::nullopt);

  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] const ControllerConfig& config() const { return effective_; }  ///< with overrides
  [[nodiscard]] const rod::WireParams& model() const { return model_; }
  /// Replaces η (e.g. new identified parameters); takes effect at the next update().
  void set_model(const rod::WireParams& model) { model_ = model; }
  /// kOpenLoop: the planned poses (empty otherwise).
  [[nodiscard]] const OpenLoopPlan& open_loop_plan() const { return open_loop_; }

 private:
  Decision finish(Decision d);
  Decision update_closed(const Pose& b, const Vec6& a, const std::optional<Mat6>& a_cov);
  /// σ of the feedback along a_t − ã (normalised metric; 0 without a covariance or at a_t).
  [[nodiscard]] double sigma_along(const Vec6& a, const Vec6& a_t, const std::optional<Mat6>& a_cov) const;
  Decision update_open(const Pose& b, const Vec6& a);

  rod::WireParams model_;
  ControllerConfig base_;
  ControllerConfig effective_;
  TaskSpec task_;
  bool active_ = false;
  int steps_ = 0;
  std::size_t waypoint_ = 0;
  Pose commanded_ = Pose::Identity();  ///< last commanded pose b_i (base wire frame)
  int requested_samples_ = 0;          ///< samples asked for the feedback update() gets next
  double initial_error_ = 0.0;
  double waypoint_initial_error_ = 0.0;
  OpenLoopPlan open_loop_;
  Decision last_;
};

}  // namespace ftwire::control
