#include "ftwire/control/control_law.hpp"

#include <cmath>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/control/step_limits.hpp"
#include "ftwire/geometry/se3.hpp"

namespace ftwire::control {

Step compute_step(const rod::WireParams& p, const Vec6& a_meas, const Vec6& a_target, double gain,
                  const StepLimits& limits, const Loading& load) {
  Step s;
  if (!a_meas.allFinite()) {
    s.error = "measured wire state is not finite";
    return s;
  }
  if (!a_target.allFinite()) {
    s.error = "target wire state is not finite";
    return s;
  }
  if (!(std::isfinite(gain) && gain > 0.0)) {
    s.error = "gain must be > 0";
    return s;
  }
  const ModelPoint fr = evaluate_model(p, load, a_meas, true, false);
  if (!fr.ok) {
    s.error = "forward model failed at the measured state: " + fr.error;
    return s;
  }
  s.jacobian = fr.jacobian;
  s.model_pose = fr.tip;
  s.measured_a = a_meas;
  const Vec6 da = a_target - a_meas;
  s.raw_twist = gain * (fr.jacobian * da);
  if (!s.raw_twist.allFinite()) {
    s.error = "the model's Jacobian is not finite at the measured state";
    return s;
  }
  s.scale = limit_scale(s.raw_twist, limits);
  if (!(s.scale > 0.0)) {
    s.error = "step limits must be > 0";
    return s;
  }
  s.twist = s.scale * s.raw_twist;
  // J⁻¹ δb = s·K·(a_t − ã) exactly, without inverting J.
  s.predicted_a = a_meas + s.scale * gain * da;
  s.ok = true;
  return s;
}

Step shortened(Step step, double factor) {
  step.twist *= factor;
  step.scale *= factor;
  step.predicted_a = step.measured_a + factor * (step.predicted_a - step.measured_a);
  return step;
}

Pose next_pose(const Pose& b, const Vec6& twist) { return b * geometry::exp_se3(twist); }

}  // namespace ftwire::control
