#include "ftwire/dds/convert.hpp"

namespace ftwire::dds {

geometry_msgs::msg::Pose to_msg(const geometry::Pose& T) {
  geometry_msgs::msg::Pose p;
  p.position(to_point(T.translation()));
  const Eigen::Quaterniond q(T.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}

geometry::Pose from_msg(const geometry_msgs::msg::Pose& p) {
  Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
  if (q.norm() < 1e-12) q = Eigen::Quaterniond::Identity();
  q.normalize();
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = from_point(p.position());
  return T;
}

geometry_msgs::msg::Point to_point(const geometry::Vec3& v) {
  geometry_msgs::msg::Point p;
  p.x(v.x());
  p.y(v.y());
  p.z(v.z());
  return p;
}

geometry::Vec3 from_point(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }

std::array<double, 6> to_array(const geometry::Vec6& a) { return {a[0], a[1], a[2], a[3], a[4], a[5]}; }

geometry::Vec6 from_array(const std::array<double, 6>& a) {
  geometry::Vec6 v;
  v << a[0], a[1], a[2], a[3], a[4], a[5];
  return v;
}

geometry_msgs::msg::Wrench to_wrench(const geometry::Vec6& tau_f) {
  geometry_msgs::msg::Wrench w;
  w.torque().x(tau_f[0]);
  w.torque().y(tau_f[1]);
  w.torque().z(tau_f[2]);
  w.force().x(tau_f[3]);
  w.force().y(tau_f[4]);
  w.force().z(tau_f[5]);
  return w;
}

geometry::Vec6 from_wrench(const geometry_msgs::msg::Wrench& w) {
  geometry::Vec6 v;
  v << w.torque().x(), w.torque().y(), w.torque().z(), w.force().x(), w.force().y(), w.force().z();
  return v;
}

}  // namespace ftwire::dds
