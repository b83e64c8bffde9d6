#include "ftwire/planning/validity.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace ftwire::planning {

namespace ob = ompl::base;

const char* to_string(Invalidity r) {
  switch (r) {
    case Invalidity::kNone:
      return "valid";
    case Invalidity::kOutOfBounds:
      return "outside the state-space bounds";
    case Invalidity::kModelFailed:
      return "forward model failed";
    case Invalidity::kSingular:
      return "singular (straight wire under pure axial force or torque)";
    case Invalidity::kUnstable:
      return "unstable (conjugate point on (0, L])";
    case Invalidity::kSelfIntersecting:
      return "self-intersecting";
    case Invalidity::kOutsideWorkspace:
      return "second gripper outside the workspace";
    case Invalidity::kCollision:
      return "collision";
  }
  return "?";
}

std::string Validity::message() const {
  std::string s = to_string(reason);
  if (!detail.empty()) s += ": " + detail;
  return s;
}

WireValidityChecker::WireValidityChecker(const ob::SpaceInformationPtr& si,
                                         std::shared_ptr<const WireStateSpace> space,
                                         const collision::Scene& scene, const PlannerConfig& config)
    : ob::StateValidityChecker(si),
      space_(std::move(space)),
      config_(config),
      collision_(scene, {space_->model().params().radius, config.collision_margin}) {}

bool WireValidityChecker::isValid(const ob::State* state) const {
  return check(space_->wrench(state)).valid();
}

Validity WireValidityChecker::check(const Vec6& a) const {
  ++checks_;
  Validity v;
  if (!a.allFinite()) {
    v.reason = Invalidity::kOutOfBounds;
    v.detail = "non-finite wrench";
    return v;
  }
  const Vec6 x = space_->model().normalise(a);
  if ((x.cwiseAbs() - config_.bound_hat).maxCoeff() > 1e-12) {
    v.reason = Invalidity::kOutOfBounds;
    return v;
  }
  v.sample = space_->model().evaluate(a);
  const ModelSample& s = v.sample;
  if (!s.ok) {
    v.reason = Invalidity::kModelFailed;
    v.detail = s.error;
  } else if (s.singular) {
    v.reason = Invalidity::kSingular;
  } else if (!s.stable) {
    v.reason = Invalidity::kUnstable;
  } else if (s.self_intersecting) {
    v.reason = Invalidity::kSelfIntersecting;
  } else if (!config_.workspace.contains(s.tip.translation())) {
    v.reason = Invalidity::kOutsideWorkspace;
    const Vec3 p = s.tip.translation();
    char buf[96];
    std::snprintf(buf, sizeof buf, "b at (%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
    v.detail = buf;
  } else {
    std::lock_guard lock(mutex_);
    if (collision_.in_collision(s.points, s.tip)) {
      v.reason = Invalidity::kCollision;
      const auto r = collision_.check(s.points, s.tip);
      if (!r.contacts.empty()) {
        const auto& c = r.contacts.front();
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s %d within margin of '%s' (distance %.1f mm, margin %.1f mm)",
                      c.segment >= 0 ? "wire segment" : "gripper shape",
                      c.segment >= 0 ? c.segment : c.gripper, c.name.c_str(), 1e3 * c.distance,
                      1e3 * config_.collision_margin);
        v.detail = buf;
      }
    }
  }
  return v;
}

double WireValidityChecker::clearance_of(const ModelSample& s) const {
  if (!s.ok) return -std::numeric_limits<double>::infinity();
  std::lock_guard lock(mutex_);
  return collision_.min_distance(s.points, s.tip);
}

}  // namespace ftwire::planning
