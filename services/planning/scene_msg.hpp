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

#include "ftwire/bridge/scene.hpp"
#include "ftwire/collision/scene.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/planning/planner.hpp"

namespace ftwire::planning_service {

/// Scene message from a collision scene (obstacles only; common/bridge does the conversion).
inline wire_msgs::msg::Scene to_msg(const collision::Scene& scene, unsigned long long revision = 0) {
  wire_msgs::msg::Scene m = bridge::to_msg(scene);
  m.revision(revision);
  return m;
}

/// Collision scene from a message. @throws collision::SceneError (one line) on an unknown kind or
/// invalid dimensions.
inline collision::Scene from_msg(const wire_msgs::msg::Scene& m, const std::string& name = "scene message") {
  std::string error;
  auto s = bridge::from_msg(m, &error);
  if (!s) throw collision::SceneError(name + ": " + error);
  s->name = name;
  return *s;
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
