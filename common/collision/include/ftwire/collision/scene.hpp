#pragma once
/// @file Obstacles and scenes for wire collision checks.
///
/// Frame: every pose here is expressed in the **base gripper's wire frame** (origin at the wire's
/// base point, x along the wire's tangent at the base; DESIGN.md §3), unless it is a gripper shape
/// attached to the second gripper, whose pose is relative to that gripper's wire frame b.
/// Units: m, rad.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"

namespace ftwire::collision {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec3;

enum class ShapeType {
  kBox,       ///< axis-aligned in its own frame, centred at the frame origin
  kCylinder,  ///< axis along its own z, centred at the frame origin
  kSphere,    ///< centred at the frame origin
};

/// "box", "cylinder", "sphere".
const char* to_string(ShapeType t);

/// One rigid primitive.
struct Obstacle {
  std::string name;
  ShapeType type = ShapeType::kBox;
  /// Box only: **full** edge lengths along its own x, y, z, m (not half-sizes; the YAML loader
  /// also accepts `half_size:` and doubles it).
  Vec3 size = Vec3::Zero();
  /// Cylinder and sphere: radius, m.
  double radius = 0.0;
  /// Cylinder only: full length along its own z, m (the cylinder spans z ∈ [−length/2, length/2]).
  double length = 0.0;
  /// Pose of the shape's own frame in the base wire frame (T_base_shape).
  Pose pose = Pose::Identity();

  static Obstacle box(std::string name, const Vec3& size, const Pose& pose = Pose::Identity());
  static Obstacle cylinder(std::string name, double radius, double length,
                           const Pose& pose = Pose::Identity());
  static Obstacle sphere(std::string name, double radius, const Pose& pose = Pose::Identity());

  /// Error message if a dimension is non-positive or non-finite or the pose is not rigid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Which gripper a gripper shape moves with.
enum class Attachment {
  kBase,  ///< fixed in the base wire frame (the base gripper)
  kTip,   ///< moves with the second gripper: world pose = b · shape.pose
};

/// A simple shape approximating a gripper (its fingers and flange).
struct GripperShape {
  Obstacle shape;  ///< pose relative to the attached gripper's wire frame
  Attachment attach = Attachment::kBase;
};

/// A list of fixed obstacles plus optional gripper shapes.
struct Scene {
  std::string name;
  std::vector<Obstacle> obstacles;
  std::vector<GripperShape> grippers;

  /// First error found (e.g. "obstacle 'left': box size must be > 0"), nothing if valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// Thrown by load_scene/parse_scene: a one-line message "<source>: <what>" (with the YAML line
/// where known), e.g. "narrow.yaml:7: obstacle 1 ('left'): unknown type 'cube'".
/// Control characters of the input quoted in the message (ftwire::text::one_line) keep it one line.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::string& what);
};

/// Loads a scene from a YAML file (format: deploy/scenes/README or the example below).
///
/// ```yaml
/// name: example
/// obstacles:
///   - name: post
///     type: box              # box | cylinder | sphere
///     size: [0.05, 0.05, 0.4]  # full edge lengths, m (or half_size: [...])
///     position: [0.4, 0.1, 0.0]  # m, base wire frame
///     rpy: [0, 0, 0]         # rad, R = Rz(yaw)·Ry(pitch)·Rx(roll); or quaternion: [w, x, y, z]
///   - {name: pole, type: cylinder, radius: 0.02, length: 0.5, position: [0.3, -0.1, 0]}
///   - {name: ball, type: sphere, radius: 0.03, position: [0.5, 0, 0.2]}
/// grippers:
///   - {name: base_fingers, attach: base, type: box, size: [0.04, 0.06, 0.02], position: [-0.02, 0, 0]}
/// ```
/// Other top-level keys (e.g. `problem:`, `description:`) are left for other readers; unknown
/// keys inside an obstacle are an error (they are usually typos).
/// @throws SceneError on a missing/unreadable file, YAML syntax error or invalid content.
Scene load_scene(const std::string& path);
/// Same as load_scene from YAML text; `source` names the text in error messages.
Scene parse_scene(const std::string& yaml_text, const std::string& source = "<string>");
/// Writes `scene` as YAML that load_scene reads back (poses as position + quaternion).
/// @throws SceneError if the file cannot be written.
void save_scene(const Scene& scene, const std::string& path);
/// YAML text of save_scene.
std::string to_yaml(const Scene& scene);

}  // namespace ftwire::collision
