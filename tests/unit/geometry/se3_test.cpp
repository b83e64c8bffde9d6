// Unit tests of the SO(3)/SE(3) helpers: identities, inverses, small and near-π angles,
// adjoint and bracket against their definitions.
#include "ftwire/geometry/se3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ftwire::geometry {
namespace {

Vec3 random_vec3(std::mt19937_64& g, double scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return {scale * u(g), scale * u(g), scale * u(g)};
}

TEST(Se3, HatVeeAndCross) {
  const Vec3 w(0.3, -1.2, 2.0);
  const Vec3 x(-0.7, 0.4, 1.1);
  EXPECT_NEAR((hat(w) * x - w.cross(x)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((vee(hat(w)) - w).norm(), 0.0, 1e-15);
}

TEST(Se3, ExpSo3MatchesAngleAxisAndIsOrthonormal) {
  std::mt19937_64 g(7);
  for (double scale : {1e-9, 1e-5, 1e-2, 0.2, 0.3, 1.0, 3.0}) {
    for (int i = 0; i < 20; ++i) {
      const Vec3 w = random_vec3(g, scale);
      const Mat3 R = exp_so3(w);
      const Mat3 ref =
          Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Vec3::UnitX()).toRotationMatrix();
      EXPECT_NEAR((R - ref).norm(), 0.0, 1e-14) << scale;
      EXPECT_NEAR((R.transpose() * R - Mat3::Identity()).norm(), 0.0, 1e-14);
      EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    }
  }
}

TEST(Se3, LogSo3InvertsExpIncludingNearPi) {
  std::mt19937_64 g(11);
  for (double th : {1e-10, 1e-6, 1e-3, 0.24, 0.26, 1.0, 2.5, M_PI - 1e-2, M_PI - 1e-4, M_PI - 1e-7}) {
    for (int i = 0; i < 10; ++i) {
      const Vec3 w = random_vec3(g, 1.0).normalized() * th;
      const Vec3 w2 = log_so3(exp_so3(w));
      EXPECT_NEAR((w2 - w).norm(), 0.0, th > 3.0 ? 1e-7 : 1e-12) << th;
    }
  }
}

TEST(Se3, ExpLogSe3RoundTrip) {
  std::mt19937_64 g(3);
  for (double scale : {1e-8, 1e-3, 0.5, 1.5}) {
    for (int i = 0; i < 20; ++i) {
      Vec6 xi;
      xi << random_vec3(g, scale), random_vec3(g, 2.0);
      const Vec6 back = log_se3(exp_se3(xi));
      EXPECT_NEAR((back - xi).norm(), 0.0, 1e-12) << scale;
    }
  }
}

TEST(Se3, ExpSe3MatchesMatrixExponentialSeries) {
  Vec6 xi;
  xi << 0.4, -0.3, 0.8, 1.0, -2.0, 0.5;
  Mat4 X = Mat4::Zero();
  X.topLeftCorner<3, 3>() = hat(xi.head<3>());
  X.topRightCorner<3, 1>() = xi.tail<3>();
  Mat4 E = Mat4::Identity();
  Mat4 term = Mat4::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * X / k;
    E += term;
  }
  EXPECT_NEAR((exp_se3(xi).matrix() - E).norm(), 0.0, 1e-13);
}

TEST(Se3, AdjointConjugatesTwists) {
  std::mt19937_64 g(5);
  const Pose T = make_pose(exp_so3(random_vec3(g, 1.0)), random_vec3(g, 1.0));
  Vec6 xi;
  xi << random_vec3(g, 0.5), random_vec3(g, 0.5);
  // T exp(ξ) T⁻¹ = exp(Ad_T ξ).
  const Pose lhs = T * exp_se3(xi) * T.inverse();
  const Pose rhs = exp_se3(adjoint(T) * xi);
  EXPECT_NEAR((lhs.matrix() - rhs.matrix()).norm(), 0.0, 1e-13);
}

TEST(Se3, AdIsTheMatrixCommutator) {
  Vec6 a;
  Vec6 b;
  a << 0.1, 0.2, -0.3, 0.4, -0.5, 0.6;
  b << -0.7, 0.3, 0.2, 0.1, 0.9, -0.4;
  auto mat = [](const Vec6& x) {
    Mat4 X = Mat4::Zero();
    X.topLeftCorner<3, 3>() = hat(x.head<3>());
    X.topRightCorner<3, 1>() = x.tail<3>();
    return X;
  };
  const Mat4 C = mat(a) * mat(b) - mat(b) * mat(a);
  const Vec6 c = ad(a) * b;
  EXPECT_NEAR((mat(c) - C).norm(), 0.0, 1e-15);
}

TEST(Se3, OrthonormalizeProjectsAndKeepsRotations) {
  std::mt19937_64 g(9);
  const Mat3 R = exp_so3(random_vec3(g, 2.0));
  EXPECT_NEAR((orthonormalize(R) - R).norm(), 0.0, 1e-14);
  Mat3 noisy = R;
  noisy(0, 1) += 1e-3;
  const Mat3 Q = orthonormalize(noisy);
  EXPECT_NEAR((Q.transpose() * Q - Mat3::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(Q.determinant(), 1.0, 1e-14);
  EXPECT_LT((Q - R).norm(), 2e-3);
}

TEST(Se3, PoseErrorSplitsRotationAndTranslation) {
  const Pose A = make_pose(exp_so3(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3));
  const Pose B = A * make_pose(exp_so3(Vec3(0.0, 0.0, 0.25)), Vec3(0.0, 0.3, 0.4));
  const PoseError e = pose_error(A, B);
  EXPECT_NEAR(e.rotation_rad, 0.25, 1e-14);
  EXPECT_NEAR(e.translation_m, 0.5, 1e-14);
}

}  // namespace
}  // namespace ftwire::geometry
