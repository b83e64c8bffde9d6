#include "ftwire/learning/pose_model.hpp"

#include "ftwire/learning/learned_backend.hpp"

namespace ftwire::learning {

std::unique_ptr<PoseModel> PoseModel::load(const std::string& path, std::string& error) {
  std::unique_ptr<PoseModel> m(new PoseModel());
  m->model_ = load_with_wire(path, ModelKind::kLambda, m->wire_, error);
  if (!m->model_) return nullptr;
  m->path_ = path;
  return m;
}

bool PoseModel::pose(const geometry::Vec6& a, geometry::Pose& b, std::string& error) const {
  std::lock_guard lock(mutex_);
  return model_->pose(a, b, error);
}

}  // namespace ftwire::learning
