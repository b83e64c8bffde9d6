#pragma once
/// @file The second gripper's pose from a separate map a → b (a learned Λ) instead of the wire
/// model's own Γ(a): planning in the F/T space with learned models (thesis ch. 5).
///
/// The planner asks a WireModel for the shape and b of each state a. Where the arm's pose for a
/// wire state is known better from data than from the rod model (a wire the model fits badly, a
/// gripper whose mounting is not the nominal one), with_pose_map() keeps the model's shape,
/// stability and self-intersection and takes b from the map. The validity checker's workspace
/// test, the gripper shapes' collision test and the planned waypoints' b then use the map's pose.
/// Frames and units as in DESIGN.md §3: a = (τ, f) in N·m and N, b in the base wire frame, m.
#include <functional>
#include <memory>
#include <string>

#include "ftwire/planning/model.hpp"

namespace ftwire::planning {

/// b for a (SI, base wire frame): true and `b`, or false and a one-line `error`. Called from the
/// planner's worker thread; a map shared between planners must serialise itself.
using PoseMap = std::function<bool(const Vec6& a, Pose& b, std::string& error)>;

/// `base` with b = pose(a) in every sample. A sample whose pose the map refuses fails
/// (ok = false, error "<name>: <why>"), so the planner rejects that state. `name` (e.g.
/// "lambda FILE") is only used in those messages. Throws std::invalid_argument on a null base
/// or an empty map.
std::shared_ptr<WireModel> with_pose_map(std::shared_ptr<WireModel> base, PoseMap pose, std::string name);

}  // namespace ftwire::planning
