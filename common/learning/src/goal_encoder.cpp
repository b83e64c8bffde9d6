#include "ftwire/learning/goal_encoder.hpp"

#include <algorithm>
#include <cmath>

#include "ftwire/learning/learned_backend.hpp"

namespace ftwire::learning {

std::unique_ptr<GoalEncoder> GoalEncoder::load(const std::string& path, std::string& error) {
  std::unique_ptr<GoalEncoder> e(new GoalEncoder());
  e->model_ = load_with_wire(path, ModelKind::kSncae, e->wire_, error);
  if (!e->model_) return nullptr;
  e->path_ = path;
  return e;
}

bool GoalEncoder::encode(const std::vector<Vec3>& shape, Vec6& a, std::string& error) const {
  const auto pts = geometry::resample_equal_arc(shape, points(), error);
  if (!pts) return false;
  std::lock_guard lock(mutex_);
  return model_->encode(*pts, a, error);
}

bool GoalEncoder::decode(const Vec6& a, std::vector<Vec3>& shape, std::string& error) const {
  std::lock_guard lock(mutex_);
  return model_->predict(a, nullptr, shape, error);
}

}  // namespace ftwire::learning
