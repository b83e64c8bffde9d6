#include "ftwire/view/scene_json.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace ftwire::view {
namespace {

using nlohmann::json;

json time_json(const builtin_interfaces::msg::Time& t) { return {{"sec", t.sec()}, {"nsec", t.nanosec()}}; }
json color_json(const Rgba& c) { return {{"r", c.r}, {"g", c.g}, {"b", c.b}, {"a", c.a}}; }
json vec_json(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
bool finite(const geometry_msgs::msg::Point& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z());
}
json identity_pose() {
  return {{"position", vec_json(0, 0, 0)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
json pose_json(const geometry_msgs::msg::Pose& p) {
  Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
  if (!(q.norm() > 1e-12) || !std::isfinite(q.norm())) q = Eigen::Quaterniond::Identity();
  q.normalize();
  return {{"position", vec_json(p.position().x(), p.position().y(), p.position().z())},
          {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
}

json entity(const std::string& id, const builtin_interfaces::msg::Time& stamp) {
  return {{"timestamp", time_json(stamp)},
          {"frame_id", kFrameId},
          {"id", id},
          {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", false},
          {"metadata", json::array()},
          {"arrows", json::array()},
          {"cubes", json::array()},
          {"spheres", json::array()},
          {"cylinders", json::array()},
          {"lines", json::array()},
          {"triangles", json::array()},
          {"texts", json::array()},
          {"models", json::array()}};
}

json line_strip(const std::vector<geometry_msgs::msg::Point>& points, const Rgba& color, double thickness) {
  json pts = json::array();
  for (const auto& p : points) {
    if (finite(p)) pts.push_back(vec_json(p.x(), p.y(), p.z()));
  }
  return {
      {"type", 0},     {"pose", identity_pose()},    {"thickness", thickness},  {"scale_invariant", false},
      {"points", pts}, {"color", color_json(color)}, {"colors", json::array()}, {"indices", json::array()}};
}

json update(json entities, bool clear_first, const builtin_interfaces::msg::Time& stamp) {
  json deletions = json::array();
  if (clear_first) deletions.push_back({{"timestamp", time_json(stamp)}, {"type", 1}, {"id", ""}});
  return {{"deletions", deletions}, {"entities", std::move(entities)}};
}

/// An arrow from the origin along `v` (length scale·|v|); nothing for a zero or non-finite v.
std::optional<json> arrow(const Eigen::Vector3d& v, double scale, const Rgba& color) {
  const double len = v.norm() * scale;
  if (!std::isfinite(len) || len < 1e-6) return std::nullopt;
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), v.normalized());
  const double head = std::min(0.3 * len, 0.03);
  return json{{"pose",
               {{"position", vec_json(0, 0, 0)},
                {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}}},
              {"shaft_length", len - head},
              {"shaft_diameter", 0.006},
              {"head_length", head},
              {"head_diameter", 0.016},
              {"color", color_json(color)}};
}

}  // namespace

json shape_update(const wire_msgs::msg::WireShape& m, const SceneStyle& style) {
  json e = entity("estimate", m.header().stamp());
  e["lines"].push_back(line_strip(m.points(), colors::kEstimate, style.wire_thickness_m));
  return update(json::array({e}), false, m.header().stamp());
}

json truth_update(const wire_msgs::msg::WireTruth& m, const SceneStyle& style) {
  json e = entity("truth", m.header().stamp());
  e["lines"].push_back(line_strip(m.points(), colors::kTruth, style.wire_thickness_m));
  return update(json::array({e}), false, m.header().stamp());
}

json markers_update(const wire_msgs::msg::MarkerSet& m, const SceneStyle& style) {
  json e = entity("markers", m.header().stamp());
  const double d = style.marker_diameter_m;
  for (const auto& p : m.markers()) {
    if (!finite(p)) continue;
    json pose = identity_pose();
    pose["position"] = vec_json(p.x(), p.y(), p.z());
    e["spheres"].push_back(
        {{"pose", pose}, {"size", vec_json(d, d, d)}, {"color", color_json(colors::kMarker)}});
  }
  return update(json::array({e}), false, m.header().stamp());
}

json obstacles_update(const wire_msgs::msg::Scene& m) {
  json entities = json::array();
  for (const auto& o : m.obstacles()) {
    json e = entity("obstacle/" + o.id(), m.header().stamp());
    const json pose = pose_json(o.pose());
    const json color = color_json(colors::kObstacle);
    switch (o.kind()) {
      case wire_msgs::msg::Obstacle_Constants::BOX:
        e["cubes"].push_back(
            {{"pose", pose}, {"size", vec_json(o.size().x(), o.size().y(), o.size().z())}, {"color", color}});
        break;
      case wire_msgs::msg::Obstacle_Constants::CYLINDER:
        e["cylinders"].push_back({{"pose", pose},
                                  {"size", vec_json(2 * o.radius(), 2 * o.radius(), o.length())},
                                  {"bottom_scale", 1.0},
                                  {"top_scale", 1.0},
                                  {"color", color}});
        break;
      case wire_msgs::msg::Obstacle_Constants::SPHERE:
        e["spheres"].push_back({{"pose", pose},
                                {"size", vec_json(2 * o.radius(), 2 * o.radius(), 2 * o.radius())},
                                {"color", color}});
        break;
      default:
        continue;  // unknown kind: not drawn (bridge::from_msg reports it to the planner)
    }
    entities.push_back(std::move(e));
  }
  return update(std::move(entities), true, m.header().stamp());
}

json plan_update(const std::vector<wire_msgs::msg::Waypoint>& waypoints,
                 const builtin_interfaces::msg::Time& stamp, const SceneStyle& style) {
  json entities = json::array();
  if (!waypoints.empty()) {
    std::vector<geometry_msgs::msg::Point> path;
    path.reserve(waypoints.size());
    for (const auto& w : waypoints) path.push_back(w.b().position());
    json p = entity("path", stamp);
    p["lines"].push_back(line_strip(path, colors::kPath, 0.5 * style.wire_thickness_m));
    entities.push_back(std::move(p));
    json g = entity("goal", stamp);
    g["lines"].push_back(line_strip(waypoints.back().shape(), colors::kGoal, 0.5 * style.wire_thickness_m));
    entities.push_back(std::move(g));
  }
  return update(std::move(entities), true, stamp);
}

json wrench_update(const wire_msgs::msg::WireState& m, const SceneStyle& style) {
  json e = entity("wrench", m.header().stamp());
  const auto& a = m.a();
  if (auto f = arrow(Eigen::Vector3d(a[3], a[4], a[5]), style.force_scale_m_per_n, colors::kForce)) {
    e["arrows"].push_back(*f);
  }
  if (auto t = arrow(Eigen::Vector3d(a[0], a[1], a[2]), style.torque_scale_m_per_nm, colors::kTorque)) {
    e["arrows"].push_back(*t);
  }
  return update(json::array({e}), false, m.header().stamp());
}

json wire_state_json(const wire_msgs::msg::WireState& m) {
  const auto& a = m.a();
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json arr = json::array();
  for (double v : a) arr.push_back(num(v));
  return {{"timestamp", time_json(m.header().stamp())},
          {"a", arr},
          {"torque", {{"x", num(a[0])}, {"y", num(a[1])}, {"z", num(a[2])}}},
          {"force", {{"x", num(a[3])}, {"y", num(a[4])}, {"z", num(a[5])}}},
          {"flags", m.flags()},
          {"seq", m.seq()},
          {"source", m.source()}};
}

namespace {
json obj(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }
json num_t() { return {{"type", "number"}}; }
json arr(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json vec3_t() { return obj({{"x", num_t()}, {"y", num_t()}, {"z", num_t()}}); }
json time_t_() { return obj({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}); }
json color_t() { return obj({{"r", num_t()}, {"g", num_t()}, {"b", num_t()}, {"a", num_t()}}); }
json pose_t() {
  return obj({{"position", vec3_t()},
              {"orientation", obj({{"x", num_t()}, {"y", num_t()}, {"z", num_t()}, {"w", num_t()}})}});
}
}  // namespace

std::string scene_update_schema() {
  const json sized = obj({{"pose", pose_t()}, {"size", vec3_t()}, {"color", color_t()}});
  json cylinder = sized;
  cylinder["properties"]["bottom_scale"] = num_t();
  cylinder["properties"]["top_scale"] = num_t();
  const json line = obj({{"type", {{"type", "integer"}}},
                         {"pose", pose_t()},
                         {"thickness", num_t()},
                         {"scale_invariant", {{"type", "boolean"}}},
                         {"points", arr(vec3_t())},
                         {"color", color_t()},
                         {"colors", arr(color_t())},
                         {"indices", arr({{"type", "integer"}})}});
  const json arrow_t = obj({{"pose", pose_t()},
                            {"shaft_length", num_t()},
                            {"shaft_diameter", num_t()},
                            {"head_length", num_t()},
                            {"head_diameter", num_t()},
                            {"color", color_t()}});
  const json entity_t = obj({{"timestamp", time_t_()},
                             {"frame_id", {{"type", "string"}}},
                             {"id", {{"type", "string"}}},
                             {"lifetime", time_t_()},
                             {"frame_locked", {{"type", "boolean"}}},
                             {"arrows", arr(arrow_t)},
                             {"cubes", arr(sized)},
                             {"spheres", arr(sized)},
                             {"cylinders", arr(cylinder)},
                             {"lines", arr(line)}});
  const json deletion =
      obj({{"timestamp", time_t_()}, {"type", {{"type", "integer"}}}, {"id", {{"type", "string"}}}});
  json schema = obj({{"deletions", arr(deletion)}, {"entities", arr(entity_t)}});
  schema["title"] = "foxglove.SceneUpdate";
  return schema.dump();
}

std::string wire_state_schema() {
  json schema = obj({{"timestamp", time_t_()},
                     {"a", arr(num_t())},
                     {"torque", vec3_t()},
                     {"force", vec3_t()},
                     {"flags", {{"type", "integer"}}},
                     {"seq", {{"type", "integer"}}},
                     {"source", {{"type", "string"}}}});
  schema["title"] = "wire_msgs/WireState";
  schema["description"] = "a = (torque, force) on the base gripper, base wire frame (N·m, N)";
  return schema.dump();
}

}  // namespace ftwire::view
