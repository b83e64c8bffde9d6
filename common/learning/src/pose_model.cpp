#include "ftwire/learning/pose_model.hpp"

#include "ftwire/learning/learned_backend.hpp"

namespace ftwire::learning {

std::unique_ptr<PoseModel> PoseModel::load(const std::string& path, std::string& error) {
  std::unique_ptr<PoseModel> m(new PoseModel());
  m->model_ = Model::load(path, error, ModelKind::kLambda);
  if (!m->model_) return nullptr;
  if (auto w = wire_from_metadata(m->model_->metadata(), m->wire_)) {
    error = path + ": " + *w;
    return nullptr;
  }
  m->path_ = path;
  return m;
}

bool PoseModel::pose(const geometry::Vec6& a, geometry::Pose& b, std::string& error) const {
  std::lock_guard lock(mutex_);
  return model_->pose(a, b, error);
}

}  // namespace ftwire::learning
