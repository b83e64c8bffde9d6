#pragma once
/// @file Fixed-size Eigen aliases used across ftwire.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ftwire::geometry {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// Rigid transform. Convention: `T_AB` maps coordinates in frame B to frame A.
using Pose = Eigen::Isometry3d;

}  // namespace ftwire::geometry
