#pragma once
/// @file Every DDS topic name of ftwire, in one place. ROS 2 prefix `rt/` so a ROS 2 machine on
/// the same domain sees them with its own tools (DESIGN.md §4).
#include <string_view>

namespace ftwire::dds::topics {

// Sensor streams (best-effort, keep-last small).
inline constexpr std::string_view kRawWrench =
    "rt/wire/ft_raw";                                         ///< geometry_msgs/WrenchStamped, sensor frame
inline constexpr std::string_view kWireState = "rt/wire/ft";  ///< wire_msgs/WireState, base wire frame
inline constexpr std::string_view kMarkers = "rt/wire/markers";               ///< wire_msgs/MarkerSet
inline constexpr std::string_view kArmState = "rt/wire/arm_state";            ///< wire_msgs/ArmState
inline constexpr std::string_view kShape = "rt/wire/shape";                   ///< wire_msgs/WireShape
inline constexpr std::string_view kShapeMarker = "rt/wire/shape_marker";      ///< visualization_msgs/Marker
inline constexpr std::string_view kModelResidual = "rt/wire/model_residual";  ///< geometry_msgs/PoseStamped
/// Simulator ground truth: no estimator subscribes to it in normal operation.
inline constexpr std::string_view kTruth = "rt/wire/sim/truth";  ///< wire_msgs/WireTruth

// Commands (reliable, keep-last 1, deadline, volatile).
inline constexpr std::string_view kGripperCommand = "rt/wire/gripper_command";  ///< wire_msgs/GripperCommand
inline constexpr std::string_view kTaskRequest = "rt/wire/task/request";        ///< wire_msgs/TaskRequest
inline constexpr std::string_view kServiceCommand = "rt/wire/service/command";  ///< wire_msgs/ServiceCommand

// Replies and status (reliable, volatile).
inline constexpr std::string_view kTaskStatus = "rt/wire/task/status";      ///< wire_msgs/TaskStatus
inline constexpr std::string_view kServiceReply = "rt/wire/service/reply";  ///< wire_msgs/ServiceReply
inline constexpr std::string_view kPlanRequest = "rt/wire/plan/request";    ///< wire_msgs/PlanRequest
inline constexpr std::string_view kPlanResult = "rt/wire/plan/result";      ///< wire_msgs/PlanResult
inline constexpr std::string_view kEvents = "rt/wire/events";               ///< wire_msgs/Event

// Latched state (reliable, transient-local, depth 1).
inline constexpr std::string_view kParams = "rt/wire/params";  ///< wire_msgs/WireParams
inline constexpr std::string_view kScene = "rt/wire/scene";    ///< wire_msgs/Scene

// Health (best-effort, liveliness).
inline constexpr std::string_view kHealth = "rt/wire/health";  ///< wire_msgs/Health

}  // namespace ftwire::dds::topics
