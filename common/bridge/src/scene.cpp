#include "ftwire/bridge/scene.hpp"

#include <wire_msgs/msg/Obstacle.h>

#include "ftwire/dds/convert.hpp"

namespace ftwire::bridge {
namespace {
std::uint8_t kind_of(collision::ShapeType t) {
  switch (t) {
    case collision::ShapeType::kBox:
      return wire_msgs::msg::Obstacle_Constants::BOX;
    case collision::ShapeType::kCylinder:
      return wire_msgs::msg::Obstacle_Constants::CYLINDER;
    case collision::ShapeType::kSphere:
      return wire_msgs::msg::Obstacle_Constants::SPHERE;
  }
  return wire_msgs::msg::Obstacle_Constants::BOX;
}
}  // namespace

wire_msgs::msg::Scene to_msg(const collision::Scene& scene) {
  wire_msgs::msg::Scene m;
  m.header().frame_id("base_wire");
  for (const auto& o : scene.obstacles) {
    wire_msgs::msg::Obstacle w;
    w.id(o.name);
    w.kind(kind_of(o.type));
    w.pose(dds::to_msg(o.pose));
    w.size().x(o.size.x());
    w.size().y(o.size.y());
    w.size().z(o.size.z());
    w.radius(o.radius);
    w.length(o.length);
    m.obstacles().push_back(w);
  }
  return m;
}

std::optional<collision::Scene> from_msg(const wire_msgs::msg::Scene& msg, std::string* error) {
  collision::Scene scene;
  scene.name = msg.header().frame_id();
  int k = 0;
  for (const auto& w : msg.obstacles()) {
    const std::string id = w.id().empty() ? "obstacle " + std::to_string(k) : w.id();
    ++k;
    const auto pose = dds::from_msg(w.pose());
    collision::Obstacle o;
    switch (w.kind()) {
      case wire_msgs::msg::Obstacle_Constants::BOX:
        o = collision::Obstacle::box(id, {w.size().x(), w.size().y(), w.size().z()}, pose);
        break;
      case wire_msgs::msg::Obstacle_Constants::CYLINDER:
        o = collision::Obstacle::cylinder(id, w.radius(), w.length(), pose);
        break;
      case wire_msgs::msg::Obstacle_Constants::SPHERE:
        o = collision::Obstacle::sphere(id, w.radius(), pose);
        break;
      default:
        if (error != nullptr) *error = "obstacle '" + id + "': unknown kind " + std::to_string(w.kind());
        return std::nullopt;
    }
    if (!pose.matrix().allFinite()) {
      if (error != nullptr) *error = "obstacle '" + id + "': non-finite pose";
      return std::nullopt;
    }
    scene.obstacles.push_back(o);
  }
  if (auto bad = scene.validate()) {
    if (error != nullptr) *error = *bad;
    return std::nullopt;
  }
  return scene;
}

}  // namespace ftwire::bridge
