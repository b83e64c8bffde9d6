#pragma once
/// @file DDS glue of the planning service (header-only so the `ftwire plan` CLI shares it):
/// wire_msgs Scene ↔ collision::Scene, and a plan result ↔ message waypoints.
///
/// Frames and units: obstacle poses in the base gripper's wire frame, m; box `size` is the full
/// edge lengths (m), cylinder `radius`/`length` (m, length along its own z), sphere `radius` (m).
/// Gripper shapes (collision::Scene::grippers) have no message field and are not transmitted.
#include <wire_msgs/msg/Obstacle.h>
#include <wire_msgs/msg/Scene.h>
#include <wire_msgs/msg/Waypoint.h>

#include <string>

#include "ftwire/collision/scene.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/planning/planner.hpp"

namespace ftwire::planning_service {

/// Scene message from a collision scene (obstacles only).
inline wire_msgs::msg::Scene to_msg(const collision::Scene& scene, unsigned long long revision = 0) {
  wire_msgs::msg::Scene m;
  m.revision(revision);
  for (const auto& o : scene.obstacles) {
    wire_msgs::msg::Obstacle x;
    x.id(o.name);
    x.pose(dds::to_msg(o.pose));
    switch (o.type) {
      case collision::ShapeType::kBox:
        x.kind(wire_msgs::msg::Obstacle_Constants::BOX);
        x.size().x(o.size.x());
        x.size().y(o.size.y());
        x.size().z(o.size.z());
        break;
      case collision::ShapeType::kCylinder:
        x.kind(wire_msgs::msg::Obstacle_Constants::CYLINDER);
        x.radius(o.radius);
        x.length(o.length);
        break;
      case collision::ShapeType::kSphere:
        x.kind(wire_msgs::msg::Obstacle_Constants::SPHERE);
        x.radius(o.radius);
        break;
    }
    m.obstacles().push_back(std::move(x));
  }
  return m;
}

/// Collision scene from a message. @throws collision::SceneError (one line) on an unknown kind or
/// invalid dimensions.
inline collision::Scene from_msg(const wire_msgs::msg::Scene& m, const std::string& name = "scene message") {
  collision::Scene s;
  s.name = name;
  int k = 0;
  for (const auto& x : m.obstacles()) {
    const std::string id = x.id().empty() ? "obstacle " + std::to_string(k) : x.id();
    const geometry::Pose pose = dds::from_msg(x.pose());
    switch (x.kind()) {
      case wire_msgs::msg::Obstacle_Constants::BOX:
        s.obstacles.push_back(
            collision::Obstacle::box(id, geometry::Vec3(x.size().x(), x.size().y(), x.size().z()), pose));
        break;
      case wire_msgs::msg::Obstacle_Constants::CYLINDER:
        s.obstacles.push_back(collision::Obstacle::cylinder(id, x.radius(), x.length(), pose));
        break;
      case wire_msgs::msg::Obstacle_Constants::SPHERE:
        s.obstacles.push_back(collision::Obstacle::sphere(id, x.radius(), pose));
        break;
      default:
        throw collision::SceneError(name + ": obstacle '" + id + "': unknown kind " +
                                    std::to_string(x.kind()));
    }
    ++k;
  }
  if (auto e = s.validate()) throw collision::SceneError(name + ": " + *e);
  return s;
}

/// Message waypoint: a (SI, base wire frame), predicted b and centreline (base wire frame, m).
inline wire_msgs::msg::Waypoint to_msg(const planning::Waypoint& w) {
  wire_msgs::msg::Waypoint m;
  m.a(dds::to_array(w.a));
  m.b(dds::to_msg(w.b));
  m.shape().reserve(w.shape.size());
  for (const auto& p : w.shape) m.shape().push_back(dds::to_point(p));
  return m;
}

}  // namespace ftwire::planning_service
