/// The 6-D rotation representation (rotation_6d.hpp), through the LibTorch Gram–Schmidt training
/// uses (gram_schmidt.hpp), in double precision.
#include "ftwire/learning/rotation_6d.hpp"

#include <torch/torch.h>

#include <cmath>

#include "gram_schmidt.hpp"

namespace ftwire::learning {

std::optional<geometry::Mat3> rotation_from_6d(const geometry::Vec3& c1, const geometry::Vec3& c2) {
  if (!c1.allFinite() || !c2.allFinite() || c1.norm() < kGramSchmidtMinNorm) return std::nullopt;
  const geometry::Vec3 r1 = c1.normalized();
  if ((c2 - r1.dot(c2) * r1).norm() < kGramSchmidtMinNorm) return std::nullopt;
  double in[6];
  for (int i = 0; i < 3; ++i) {
    in[i] = c1(i);
    in[3 + i] = c2(i);
  }
  torch::NoGradGuard g;
  const torch::Tensor r =
      detail::gram_schmidt(torch::from_blob(in, {1, 6}, torch::kDouble), kGramSchmidtMinNorm).contiguous();
  const double* p = r.data_ptr<double>();  // (1, 3, 3) row-major: p[3·row + col]
  geometry::Mat3 out;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) out(row, col) = p[3 * row + col];
  return out;
}

geometry::Vec6 rotation_to_6d(const geometry::Mat3& r) {
  geometry::Vec6 s;
  s << r.col(0), r.col(1);
  return s;
}

double rotation_angle_deg(const geometry::Mat3& a, const geometry::Mat3& b) {
  // atan2(sin θ, cos θ) of the relative rotation: accurate at small and large angles alike.
  const geometry::Mat3 r = a.transpose() * b;
  const double s = 0.5 * geometry::Vec3(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1)).norm();
  const double c = 0.5 * (r.trace() - 1.0);
  return std::atan2(s, c) * 180.0 / M_PI;
}

}  // namespace ftwire::learning
