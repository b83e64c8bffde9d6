#include "ftwire/planning/goal.hpp"

#include <cstdio>

namespace ftwire::planning {

GoalSpec GoalSpec::from_wrench(const Vec6& a) {
  GoalSpec g;
  g.kind = Kind::kWrench;
  g.wrench = a;
  return g;
}

GoalSpec GoalSpec::from_shape(std::vector<Vec3> points, std::optional<Vec6> seed) {
  GoalSpec g;
  g.kind = Kind::kShape;
  g.shape = std::move(points);
  g.shape_seed = seed;
  return g;
}

ResolvedGoal resolve_goal(const GoalSpec& goal, const WireModel& model, const ShapeEncoder* encoder) {
  ResolvedGoal r;
  if (goal.kind == GoalSpec::Kind::kWrench) {
    if (!goal.wrench.allFinite()) {
      r.error = "goal wrench is not finite";
      return r;
    }
    r.ok = true;
    r.a = goal.wrench;
    r.source = "wrench";
    return r;
  }
  if (goal.shape.size() < 3) {
    r.error = "goal shape needs at least 3 points";
    return r;
  }
  for (const auto& p : goal.shape) {
    if (!p.allFinite()) {
      r.error = "goal shape has a non-finite point";
      return r;
    }
  }
  std::optional<Vec6> seed = goal.shape_seed;
  r.source = "shape fit";
  if (encoder != nullptr) {
    if (auto a = encoder->encode(goal.shape)) {
      seed = *a;
      r.source = "encoder " + encoder->name() + " + shape fit";
    }
  }
  const ShapeFitOutcome fit = model.fit_shape(goal.shape, seed);
  if (!fit.ok) {
    r.error = "goal shape fit failed: " + fit.error;
    return r;
  }
  r.fit_rms = fit.rms;
  if (!(fit.rms <= goal.max_fit_rms)) {
    char buf[128];
    std::snprintf(buf, sizeof buf,
                  "goal shape fit failed: rms %.1f mm > %.1f mm (shape not reachable by the wire)",
                  1e3 * fit.rms, 1e3 * goal.max_fit_rms);
    r.error = buf;
    return r;
  }
  r.ok = true;
  r.a = fit.a;
  return r;
}

}  // namespace ftwire::planning
