#pragma once
/// @file The MCAP ROS 2 profile as ftwire writes it: Header profile "ros2", schemas "ros2msg"
/// named the rosidl way, channels "cdr" (messages as DDS serialises them, 4-byte encapsulation
/// header first) on the ROS topic name, with the `offered_qos_profiles` metadata `ros2 bag play`
/// uses to re-offer the topic.
#include <string>
#include <string_view>

namespace ftwire::mcap::ros2 {

inline constexpr std::string_view kProfile = "ros2";
inline constexpr std::string_view kSchemaEncoding = "ros2msg";
inline constexpr std::string_view kMessageEncoding = "cdr";

/// Fast DDS type name (fastddsgen -typeros2) → rosidl name:
/// "wire_msgs::msg::dds_::WireState_" (or "wire_msgs::msg::WireState") → "wire_msgs/msg/WireState".
std::string type_name(std::string_view dds_type_name);

/// DDS topic → ROS topic: "rt/wire/ft" → "/wire/ft"; a name without the `rt/` prefix is kept.
std::string ros_topic(std::string_view dds_topic);
/// ROS topic → DDS topic: "/wire/ft" → "rt/wire/ft"; a name already starting with `rt/` is kept.
std::string dds_topic(std::string_view ros_topic);

/// The `offered_qos_profiles` channel metadata (YAML, rosbag2's layout) of one offered QoS:
/// reliable or best effort, transient-local or volatile, keep-last `depth`.
std::string offered_qos_yaml(bool reliable, bool transient_local, int depth);

}  // namespace ftwire::mcap::ros2
