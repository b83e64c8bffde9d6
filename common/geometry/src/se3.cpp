#include "ftwire/geometry/se3.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace ftwire::geometry {

Mat3 hat(const Vec3& w) {
  Mat3 W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

Vec3 vee(const Mat3& W) { return {0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1))}; }

Mat3 exp_so3(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const double th = std::sqrt(th2);
  double A = 0.0;
  double B = 0.0;
  if (th < 1e-4) {
    A = 1.0 - th2 / 6.0 + th2 * th2 / 120.0;
    B = 0.5 - th2 / 24.0 + th2 * th2 / 720.0;
  } else {
    A = std::sin(th) / th;
    B = (1.0 - std::cos(th)) / th2;
  }
  const Mat3 W = hat(w);
  return Mat3::Identity() + A * W + B * W * W;
}

Vec3 log_so3(const Mat3& R) {
  const double cos_th = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
  const double th = std::acos(cos_th);
  if (th < 1e-4) {
    // sin(th)/th ≈ 1 - th²/6
    return vee(R) * (1.0 + th * th / 6.0);
  }
  if (M_PI - th < 1e-3) {
    // Near π: axis from the symmetric part, sign from the skew part.
    const Mat3 S = 0.5 * (R + R.transpose()) - cos_th * Mat3::Identity();
    int k = 0;
    S.diagonal().maxCoeff(&k);
    Vec3 axis = S.col(k) / std::sqrt(std::max(S(k, k), 1e-300));
    axis.normalize();
    const Vec3 s = vee(R);
    if (axis.dot(s) < 0.0) axis = -axis;
    return axis * th;
  }
  return vee(R) * (th / std::sin(th));
}

namespace {
/// Left Jacobian V(ω) of SO(3), so that exp_se3 translation is V v.
Mat3 left_jacobian(const Vec3& w) {
  const double th2 = w.squaredNorm();
  const double th = std::sqrt(th2);
  double B = 0.0;
  double C = 0.0;
  if (th < 1e-4) {
    B = 0.5 - th2 / 24.0;
    C = 1.0 / 6.0 - th2 / 120.0;
  } else {
    B = (1.0 - std::cos(th)) / th2;
    C = (th - std::sin(th)) / (th2 * th);
  }
  const Mat3 W = hat(w);
  return Mat3::Identity() + B * W + C * W * W;
}
}  // namespace

Pose exp_se3(const Vec6& xi) {
  const Vec3 w = xi.head<3>();
  const Vec3 v = xi.tail<3>();
  return make_pose(exp_so3(w), left_jacobian(w) * v);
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
