#include "ftwire/planning/validity.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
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

std::size_t WireValidityChecker::KeyHash::operator()(const Key& k) const noexcept {
  std::size_t h = 1469598103934665603ull;
  for (double d : k) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
    h ^= h >> 29;
  }
  return h;
}

void WireValidityChecker::reset_checks() {
  checks_ = 0;
  evaluations_ = 0;
  std::lock_guard lock(cache_mutex_);
  cache_.clear();
}

bool WireValidityChecker::isValid(const ob::State* state) const { return check_state(state).valid(); }

Validity WireValidityChecker::check_state(const ob::State* state) const {
  ++checks_;
  const auto* values = state->as<WireStateSpace::StateType>()->values;
  Key key;
  for (std::size_t i = 0; i < 6; ++i) key[i] = values[i];
  {
    std::lock_guard lock(cache_mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  Validity v = evaluate(space_->wrench(state));
  std::lock_guard lock(cache_mutex_);
  if (cache_.size() < kCacheCapacity) {
    Validity& slot = cache_[key];
    slot = v;
    if (!slot.valid()) slot.sample = ModelSample{};  // only valid states need their shape again
  }
  return v;
}

Validity WireValidityChecker::check(const Vec6& a) const {
  ++checks_;
  return evaluate(a);
}

Validity WireValidityChecker::evaluate(const Vec6& a) const {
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
  ++evaluations_;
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
