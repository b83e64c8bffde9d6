#pragma once
/// @file wire_msgs/Scene ↔ collision::Scene. Poses in the base gripper's wire frame; box sizes
/// are full edge lengths (m) on both sides.
#include <wire_msgs/msg/Scene.h>

#include <optional>
#include <string>

#include "ftwire/collision/scene.hpp"

namespace ftwire::bridge {

wire_msgs::msg::Scene to_msg(const collision::Scene& scene);
/// The obstacles of a Scene message; a one-line error in *error (and nothing) if one is invalid
/// (unknown kind, non-positive size, non-finite pose).
std::optional<collision::Scene> from_msg(const wire_msgs::msg::Scene& msg, std::string* error);

}  // namespace ftwire::bridge
