#include "ftwire/geometry/se3.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "ftwire/geometry/so3_series.hpp"

namespace ftwire::geometry {

Mat3 hat(const Vec3& w) {
  Mat3 W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

Vec3 vee(const Mat3& W) {
  return {0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1))};
}

Mat3 exp_so3(const Vec3& w) {
  const So3Coefficients k = so3_coefficients(w.squaredNorm());
  const Mat3 W = hat(w);
  return Mat3::Identity() + k.A * W + k.B * W * W;
}

Vec3 log_so3(const Mat3& R) {
  // θ from atan2(sin θ, cos θ): accurate to round-off at 0 and π (acos is not).
  const Vec3 s = vee(R);  // sin θ · axis
  const double sin_th = s.norm();
  const double cos_th = 0.5 * (R.trace() - 1.0);
  const double th = std::atan2(sin_th, cos_th);
  if (th < 0.25) {
    // θ / sin θ from the series of A = sin θ / θ.
    return s / so3_coefficients(th * th).A;
  }
  if (M_PI - th < 1e-3) {
    // Near π the skew part vanishes: axis from the symmetric part (1 − cos θ) a aᵀ, sign from
    // the skew part when it is still readable.
    const Mat3 S = 0.5 * (R + R.transpose()) - cos_th * Mat3::Identity();
    int k = 0;
    S.diagonal().maxCoeff(&k);
    Vec3 axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
    axis.normalize();
    if (axis.dot(s) < 0.0) axis = -axis;
    return axis * th;
  }
  return s * (th / sin_th);
}

namespace {
/// Left Jacobian V(ω) of SO(3), so that exp_se3 translation is V v.
Mat3 left_jacobian(const Vec3& w) {
  const So3Coefficients k = so3_coefficients(w.squaredNorm());
  const Mat3 W = hat(w);
  return Mat3::Identity() + k.B * W + k.C * W * W;
}
}  // namespace

Pose exp_se3(const Vec6& xi) {
  const Vec3 w = xi.head<3>();
  const Vec3 v = xi.tail<3>();
  const So3Coefficients k = so3_coefficients(w.squaredNorm());
  const Mat3 W = hat(w);
  const Mat3 W2 = W * W;
  return make_pose(Mat3::Identity() + k.A * W + k.B * W2, v + k.B * (W * v) + k.C * (W2 * v));
}

Vec6 log_se3(const Pose& T) {
  const Vec3 w = log_so3(T.linear());
  const Mat3 V = left_jacobian(w);
  Vec6 xi;
  xi.head<3>() = w;
  xi.tail<3>() = V.partialPivLu().solve(T.translation());
  return xi;
}

Mat6 adjoint(const Pose& T) {
  Mat6 A = Mat6::Zero();
  const Mat3 R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = hat(T.translation()) * R;
  return A;
}

Mat6 ad(const Vec6& xi) {
  Mat6 A = Mat6::Zero();
  const Mat3 W = hat(xi.head<3>());
  A.topLeftCorner<3, 3>() = W;
  A.bottomRightCorner<3, 3>() = W;
  A.bottomLeftCorner<3, 3>() = hat(xi.tail<3>());
  return A;
}

Pose make_pose(const Mat3& R, const Vec3& p) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Mat3 orthonormalize(const Mat3& R) {
  const Eigen::JacobiSVD<Mat3> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 Q = svd.matrixU() * svd.matrixV().transpose();
  if (Q.determinant() < 0.0) {
    Mat3 U = svd.matrixU();
    U.col(2) *= -1.0;
    Q = U * svd.matrixV().transpose();
  }
  return Q;
}

PoseError pose_error(const Pose& reference, const Pose& measured) {
  const Pose d = reference.inverse() * measured;
  return {log_so3(d.linear()).norm(), d.translation().norm()};
}

}  // namespace ftwire::geometry
