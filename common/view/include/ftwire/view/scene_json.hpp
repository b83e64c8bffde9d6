#pragma once
/// @file ftwire's DDS messages as Foxglove messages in JSON: `foxglove.SceneUpdate` for what
/// the 3-D panel draws (wire estimate and truth as line strips, markers as spheres, obstacles,
/// the planned path and goal shape, the wrench as arrows), and the wire state as plain JSON for
/// plots. All geometry stays in the base gripper's wire frame (frame_id "base_wire", metres).
/// Non-finite coordinates are left out (a line keeps its finite points), never sent as null.
#include <wire_msgs/msg/MarkerSet.h>
#include <wire_msgs/msg/PlanResult.h>
#include <wire_msgs/msg/Scene.h>
#include <wire_msgs/msg/TaskRequest.h>
#include <wire_msgs/msg/WireShape.h>
#include <wire_msgs/msg/WireState.h>
#include <wire_msgs/msg/WireTruth.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftwire::view {

/// The frame every entity is drawn in.
inline constexpr const char* kFrameId = "base_wire";

/// RGBA in 0..1 (Foxglove's Color).
struct Rgba {
  double r, g, b, a;
};

/// The colours the page and Foxglove show (one place, so the page's pixel test knows them).
namespace colors {
inline constexpr Rgba kEstimate{1.0, 0.5, 0.0, 1.0};     ///< estimated wire: orange
inline constexpr Rgba kTruth{0.1, 0.75, 0.2, 1.0};       ///< simulator's true wire: green
inline constexpr Rgba kMarker{0.15, 0.35, 1.0, 1.0};     ///< mocap markers: blue
inline constexpr Rgba kObstacle{0.55, 0.55, 0.6, 0.45};  ///< obstacles: translucent grey
inline constexpr Rgba kPath{0.6, 0.2, 0.85, 1.0};        ///< planned second-gripper path: purple
inline constexpr Rgba kGoal{1.0, 0.2, 0.6, 1.0};         ///< goal shape: pink
inline constexpr Rgba kForce{0.9, 0.1, 0.1, 1.0};        ///< force on the base gripper: red
inline constexpr Rgba kTorque{0.95, 0.85, 0.1, 1.0};     ///< torque on the base gripper: yellow
}  // namespace colors

/// Drawing sizes of the scene (m) and the wrench arrows' scales.
struct SceneStyle {
  double wire_thickness_m = 0.006;
  double marker_diameter_m = 0.012;
  double force_scale_m_per_n = 0.02;   ///< arrow length per newton
  double torque_scale_m_per_nm = 0.5;  ///< arrow length per newton-metre
};

/// SceneUpdate with entity "estimate": the estimated shape (line strip, kEstimate).
nlohmann::json shape_update(const wire_msgs::msg::WireShape& m, const SceneStyle& style = {});
/// SceneUpdate with entity "truth": the simulator's true shape (line strip, kTruth).
nlohmann::json truth_update(const wire_msgs::msg::WireTruth& m, const SceneStyle& style = {});
/// SceneUpdate with entity "markers": one sphere per marker.
nlohmann::json markers_update(const wire_msgs::msg::MarkerSet& m, const SceneStyle& style = {});
/// SceneUpdate replacing all obstacles: one entity per obstacle (cube, cylinder or sphere).
nlohmann::json obstacles_update(const wire_msgs::msg::Scene& m);
/// SceneUpdate replacing the plan: entity "path" (second gripper's positions along the
/// waypoints) and entity "goal" (the last waypoint's shape). An empty plan clears both.
nlohmann::json plan_update(const std::vector<wire_msgs::msg::Waypoint>& waypoints,
                           const builtin_interfaces::msg::Time& stamp, const SceneStyle& style = {});
/// SceneUpdate with entity "wrench": force and torque arrows at the base gripper.
nlohmann::json wrench_update(const wire_msgs::msg::WireState& m, const SceneStyle& style = {});
/// The wire state as JSON: {timestamp, a[6], torque{x,y,z}, force{x,y,z}, flags, seq, source}.
nlohmann::json wire_state_json(const wire_msgs::msg::WireState& m);

/// JSON Schemas (as text) of the messages above: "foxglove.SceneUpdate" (the fields ftwire
/// fills) and "wire_msgs/WireState".
std::string scene_update_schema();
std::string wire_state_schema();

}  // namespace ftwire::view
