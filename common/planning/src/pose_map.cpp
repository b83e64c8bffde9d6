#include "ftwire/planning/pose_map.hpp"

#include <stdexcept>
#include <utility>

namespace ftwire::planning {
namespace {

class PoseMappedModel final : public WireModel {
 public:
  PoseMappedModel(std::shared_ptr<WireModel> base, PoseMap pose, std::string name)
      : base_(std::move(base)), pose_(std::move(pose)), name_(std::move(name)) {
    if (!base_) throw std::invalid_argument("with_pose_map: no base model");
    if (!pose_) throw std::invalid_argument("with_pose_map: no pose map");
  }

  [[nodiscard]] ModelSample evaluate(const Vec6& a) const override {
    ModelSample s = base_->evaluate(a);
    if (!s.ok || s.singular) return s;  // the model's own verdict comes first
    std::string why;
    Pose b = Pose::Identity();
    if (!pose_(a, b, why)) {
      s.ok = false;
      s.error = name_ + ": " + why;
      return s;
    }
    if (!b.matrix().allFinite()) {
      s.ok = false;
      s.error = name_ + ": pose is not finite";
      return s;
    }
    s.tip = b;
    return s;
  }
  [[nodiscard]] Vec6 normalise(const Vec6& a) const override { return base_->normalise(a); }
  [[nodiscard]] Vec6 denormalise(const Vec6& a_hat) const override { return base_->denormalise(a_hat); }
  [[nodiscard]] ShapeFitOutcome fit_shape(const std::vector<Vec3>& points,
                                          const std::optional<Vec6>& seed) const override {
    return base_->fit_shape(points, seed);
  }
  [[nodiscard]] const rod::WireParams& params() const override { return base_->params(); }

 private:
  std::shared_ptr<WireModel> base_;
  PoseMap pose_;
  std::string name_;
};

}  // namespace

std::shared_ptr<WireModel> with_pose_map(std::shared_ptr<WireModel> base, PoseMap pose, std::string name) {
  return std::make_shared<PoseMappedModel>(std::move(base), std::move(pose), std::move(name));
}

}  // namespace ftwire::planning
