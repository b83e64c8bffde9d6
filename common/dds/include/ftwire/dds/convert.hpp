#pragma once
/// @file Conversions between Eigen types (ftwire::geometry) and ROS-layout messages.
#include <geometry_msgs/msg/Point.h>
#include <geometry_msgs/msg/Pose.h>
#include <geometry_msgs/msg/Vector3.h>
#include <geometry_msgs/msg/Wrench.h>

#include <array>

#include "ftwire/geometry/types.hpp"

namespace ftwire::dds {

geometry_msgs::msg::Pose to_msg(const geometry::Pose& T);
/// Pose from a message; the quaternion is normalised (a zero quaternion gives identity).
geometry::Pose from_msg(const geometry_msgs::msg::Pose& p);
geometry_msgs::msg::Point to_point(const geometry::Vec3& v);
geometry::Vec3 from_point(const geometry_msgs::msg::Point& p);
std::array<double, 6> to_array(const geometry::Vec6& a);
geometry::Vec6 from_array(const std::array<double, 6>& a);
/// geometry_msgs/Wrench (force, torque) from a torque-first wrench (τ, f).
geometry_msgs::msg::Wrench to_wrench(const geometry::Vec6& tau_f);
/// Torque-first wrench (τ, f) from geometry_msgs/Wrench.
geometry::Vec6 from_wrench(const geometry_msgs::msg::Wrench& w);

}  // namespace ftwire::dds
