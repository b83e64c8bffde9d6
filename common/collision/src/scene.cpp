#include "ftwire/collision/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "ftwire/text/one_line.hpp"
#include "ftwire/text/utf8.hpp"

namespace ftwire::collision {

SceneError::SceneError(const std::string& what) : std::runtime_error(text::one_line(what)) {}

namespace {

bool finite_positive(double x) { return std::isfinite(x) && x > 0.0; }

std::optional<std::string> check_pose(const Pose& p) {
  if (!p.matrix().allFinite()) return "pose is not finite";
  const Mat3 R = p.linear();
  if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.0) {
    return "pose rotation is not a rotation matrix";
  }
  return std::nullopt;
}

// ---------------------------------------------------------------- YAML reading helpers
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    std::ostringstream s;
    s << source_;
    if (at.IsDefined() && at.Mark().line >= 0) s << ':' << at.Mark().line + 1;
    s << ": " << what;
    throw SceneError(s.str());
  }

  double number(const YAML::Node& n, const std::string& ctx) const {
    if (!n.IsScalar()) fail(n, ctx + " must be a number");
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, ctx + " must be finite");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, ctx + " must be a number, got '" + n.Scalar() + "'");
    }
  }

  std::vector<double> numbers(const YAML::Node& n, std::size_t count, const std::string& ctx) const {
    if (!n.IsSequence() || n.size() != count) {
      fail(n, ctx + " must be a list of " + std::to_string(count) + " numbers");
    }
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], ctx));
    return v;
  }

  std::string text(const YAML::Node& n, const std::string& ctx) const {
    if (!n.IsScalar()) fail(n, ctx + " must be a string");
    // Names come back in logs, events, markers and to_yaml: printable UTF-8 only.
    if (!text::is_printable_utf8(n.Scalar()))
      fail(n, ctx + " must be printable UTF-8 text, got '" + text::one_line(n.Scalar()) + "'");
    return n.Scalar();
  }

  Obstacle obstacle(const YAML::Node& n, const std::string& ctx,
                    const std::set<std::string>& extra = {}) const {
    if (!n.IsMap()) fail(n, ctx + " must be a map");
    static const std::set<std::string> known = {"name",   "type",     "size",       "half_size", "radius",
                                                "length", "position", "quaternion", "rpy"};
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      if (!known.contains(key) && !extra.contains(key)) fail(kv.first, ctx + ": unknown key '" + key + "'");
    }
    Obstacle o;
    o.name = n["name"] ? text(n["name"], ctx + " name") : std::string{};
    const std::string c = o.name.empty() ? ctx : ctx + " ('" + o.name + "')";
    if (!n["type"]) fail(n, c + ": missing 'type' (box, cylinder or sphere)");
    const std::string type = text(n["type"], c + " type");
    auto require = [&](const char* key) {
      if (!n[key]) fail(n, c + ": " + type + " needs '" + key + "'");
      return n[key];
    };
    auto forbid = [&](std::initializer_list<const char*> keys) {
      for (const char* k : keys) {
        if (n[k]) fail(n[k], c + ": '" + k + "' does not apply to a " + type);
      }
    };
    if (type == "box") {
      o.type = ShapeType::kBox;
      forbid({"radius", "length"});
      if (n["size"] && n["half_size"]) fail(n, c + ": give either 'size' or 'half_size', not both");
      if (n["half_size"]) {
        const auto v = numbers(n["half_size"], 3, c + " half_size");
        o.size = 2.0 * Vec3(v[0], v[1], v[2]);
      } else {
        const auto v = numbers(require("size"), 3, c + " size");
        o.size = Vec3(v[0], v[1], v[2]);
      }
    } else if (type == "cylinder") {
      o.type = ShapeType::kCylinder;
      forbid({"size", "half_size"});
      o.radius = number(require("radius"), c + " radius");
      o.length = number(require("length"), c + " length");
    } else if (type == "sphere") {
      o.type = ShapeType::kSphere;
      forbid({"size", "half_size", "length"});
      o.radius = number(require("radius"), c + " radius");
    } else {
      fail(n["type"], c + ": unknown type '" + type + "' (box, cylinder or sphere)");
    }
    Pose pose = Pose::Identity();
    if (n["position"]) {
      const auto v = numbers(n["position"], 3, c + " position");
      pose.translation() = Vec3(v[0], v[1], v[2]);
    }
    if (n["quaternion"] && n["rpy"]) fail(n, c + ": give either 'quaternion' or 'rpy', not both");
    if (n["quaternion"]) {
      const auto q = numbers(n["quaternion"], 4, c + " quaternion [w, x, y, z]");
      Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
      if (std::abs(quat.norm() - 1.0) > 1e-3) fail(n["quaternion"], c + ": quaternion must have unit norm");
      pose.linear() = quat.normalized().toRotationMatrix();
    } else if (n["rpy"]) {
      const auto r = numbers(n["rpy"], 3, c + " rpy");
      pose.linear() = (Eigen::AngleAxisd(r[2], Vec3::UnitZ()) * Eigen::AngleAxisd(r[1], Vec3::UnitY()) *
                       Eigen::AngleAxisd(r[0], Vec3::UnitX()))
                          .toRotationMatrix();
    }
    o.pose = pose;
    if (auto err = o.validate()) fail(n, c + ": " + *err);
    return o;
  }

 private:
  std::string source_;
};

void emit_obstacle(YAML::Emitter& e, const Obstacle& o) {
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << o.name;
  e << YAML::Key << "type" << YAML::Value << to_string(o.type);
  auto vec = [&](const char* key, std::initializer_list<double> v) {
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : v) e << x;
    e << YAML::EndSeq;
  };
  switch (o.type) {
    case ShapeType::kBox:
      vec("size", {o.size.x(), o.size.y(), o.size.z()});
      break;
    case ShapeType::kCylinder:
      e << YAML::Key << "radius" << YAML::Value << o.radius;
      e << YAML::Key << "length" << YAML::Value << o.length;
      break;
    case ShapeType::kSphere:
      e << YAML::Key << "radius" << YAML::Value << o.radius;
      break;
  }
  const Vec3 p = o.pose.translation();
  const Eigen::Quaterniond q(Mat3(o.pose.linear()));
  vec("position", {p.x(), p.y(), p.z()});
  vec("quaternion", {q.w(), q.x(), q.y(), q.z()});
  e << YAML::EndMap;
}

}  // namespace

const char* to_string(ShapeType t) {
  switch (t) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kCylinder:
      return "cylinder";
    case ShapeType::kSphere:
      return "sphere";
  }
  return "?";
}

Obstacle Obstacle::box(std::string name, const Vec3& size, const Pose& pose) {
  Obstacle o;
  o.name = std::move(name);
  o.type = ShapeType::kBox;
  o.size = size;
  o.pose = pose;
  return o;
}

Obstacle Obstacle::cylinder(std::string name, double radius, double length, const Pose& pose) {
  Obstacle o;
  o.name = std::move(name);
  o.type = ShapeType::kCylinder;
  o.radius = radius;
  o.length = length;
  o.pose = pose;
  return o;
}

Obstacle Obstacle::sphere(std::string name, double radius, const Pose& pose) {
  Obstacle o;
  o.name = std::move(name);
  o.type = ShapeType::kSphere;
  o.radius = radius;
  o.pose = pose;
  return o;
}

std::optional<std::string> Obstacle::validate() const {
  switch (type) {
    case ShapeType::kBox:
      if (!(finite_positive(size.x()) && finite_positive(size.y()) && finite_positive(size.z()))) {
        return "box size must be finite and > 0";
      }
      break;
    case ShapeType::kCylinder:
      if (!finite_positive(radius) || !finite_positive(length))
        return "cylinder radius and length must be > 0";
      break;
    case ShapeType::kSphere:
      if (!finite_positive(radius)) return "sphere radius must be > 0";
      break;
  }
  return check_pose(pose);
}

std::optional<std::string> Scene::validate() const {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    if (auto err = obstacles[i].validate()) {
      return "obstacle " + std::to_string(i) + " ('" + obstacles[i].name + "'): " + *err;
    }
  }
  for (std::size_t i = 0; i < grippers.size(); ++i) {
    if (auto err = grippers[i].shape.validate()) {
      return "gripper shape " + std::to_string(i) + " ('" + grippers[i].shape.name + "'): " + *err;
    }
  }
  return std::nullopt;
}

Scene parse_scene(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw SceneError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  Reader rd(source);
  if (!root.IsMap()) rd.fail(root, "a scene must be a YAML map with an 'obstacles' list");
  Scene scene;
  if (root["name"]) scene.name = rd.text(root["name"], "name");
  if (!root["obstacles"]) rd.fail(root, "missing 'obstacles' (use 'obstacles: []' for an empty scene)");
  const YAML::Node obs = root["obstacles"];
  if (!obs.IsSequence()) rd.fail(obs, "'obstacles' must be a list");
  for (std::size_t i = 0; i < obs.size(); ++i) {
    scene.obstacles.push_back(rd.obstacle(obs[i], "obstacle " + std::to_string(i)));
  }
  if (root["grippers"]) {
    const YAML::Node gr = root["grippers"];
    if (!gr.IsSequence()) rd.fail(gr, "'grippers' must be a list");
    for (std::size_t i = 0; i < gr.size(); ++i) {
      const std::string ctx = "gripper shape " + std::to_string(i);
      GripperShape g;
      g.shape = rd.obstacle(gr[i], ctx, {"attach"});
      const std::string attach = gr[i]["attach"] ? rd.text(gr[i]["attach"], ctx + " attach") : "base";
      if (attach == "base") {
        g.attach = Attachment::kBase;
      } else if (attach == "tip") {
        g.attach = Attachment::kTip;
      } else {
        rd.fail(gr[i]["attach"], ctx + ": attach must be 'base' or 'tip', got '" + attach + "'");
      }
      scene.grippers.push_back(g);
    }
  }
  return scene;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw SceneError(path + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

std::string to_yaml(const Scene& scene) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << scene.name;
  e << YAML::Key << "obstacles" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : scene.obstacles) emit_obstacle(e, o);
  e << YAML::EndSeq;
  if (!scene.grippers.empty()) {
    e << YAML::Key << "grippers" << YAML::Value << YAML::BeginSeq;
    for (const auto& g : scene.grippers) {
      // Emit the shape map and add `attach` by re-parsing: keeps one emitter for shapes.
      YAML::Emitter one;
      one.SetDoublePrecision(17);
      emit_obstacle(one, g.shape);
      YAML::Node node = YAML::Load(one.c_str());
      node["attach"] = g.attach == Attachment::kBase ? "base" : "tip";
      e << node;
    }
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

void save_scene(const Scene& scene, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw SceneError(path + ": cannot write scene file");
  out << to_yaml(scene);
  if (!out) throw SceneError(path + ": error while writing scene file");
}

}  // namespace ftwire::collision
