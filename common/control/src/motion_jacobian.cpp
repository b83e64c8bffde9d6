#include "ftwire/control/motion_jacobian.hpp"

#include <stdexcept>

#include "ftwire/control/forward_model.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::control {

MotionJacobian::MotionJacobian(const rod::WireParams& p, const Loading& load) : params_(p), load_(load) {
  if (auto e = p.validate()) throw std::invalid_argument(*e);
  if (auto e = load.validate()) throw std::invalid_argument(*e);
}

std::optional<Mat6> MotionJacobian::at(const Pose& b, const Vec6& measured, std::string* error) {
  auto fail = [&](const std::string& why) -> std::optional<Mat6> {
    equilibrium_.reset();
    if (error != nullptr) *error = why;
    return std::nullopt;
  };
  if (!b.matrix().allFinite() || !measured.allFinite()) return fail("non-finite pose or wrench");
  const bool fresh = !equilibrium_;
  const Vec6 seed = fresh ? measured : *equilibrium_;
  std::string why;
  const auto eq = model_equilibrium(params_, load_, b, seed, &why);
  if (!eq) return fail("no equilibrium at the arm's pose: " + why);
  if (fresh && rod::distance(params_, *eq, measured) > max_seed_distance)
    return fail("the equilibrium at the arm's pose is far from the measured wrench (another branch?)");
  const ModelPoint mp = evaluate_model(params_, load_, *eq, true, false);
  if (!mp.ok) return fail(mp.error);
  if (mp.singular) return fail("singular configuration");
  equilibrium_ = eq;
  return mp.jacobian;
}

}  // namespace ftwire::control
