#include "ftwire/planning/problem.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <initializer_list>
#include <string_view>

namespace ftwire::planning {
namespace {

/// Concatenation by append (a chain of operator+ trips a GCC 12 -Wrestrict false positive).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string s;
  for (auto p : parts) s.append(p);
  return s;
}

struct Ctx {
  std::string path;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const {
    std::string where = path;
    if (n.IsDefined() && n.Mark().line >= 0) {
      where += ':';
      where += std::to_string(n.Mark().line + 1);
    }
    throw collision::SceneError(cat({where, ": problem: ", what}));
  }
  std::vector<double> list(const YAML::Node& n, std::size_t count, const std::string& what) const {
    if (!n.IsSequence() || n.size() != count)
      fail(n, cat({what, " must be a list of ", std::to_string(count), " numbers"}));
    std::vector<double> v;
    for (std::size_t i = 0; i < count; ++i) v.push_back(number(n[i], what));
    return v;
  }
  double number(const YAML::Node& n, const std::string& what) const {
    try {
      const double v = n.as<double>();
      if (std::isfinite(v)) return v;
    } catch (const YAML::Exception&) {
    }
    fail(n, cat({what, " must be a finite number"}));
  }
};

Vec6 vec6(const std::vector<double>& v) {
  Vec6 x;
  for (int i = 0; i < 6; ++i) x(i) = v[static_cast<std::size_t>(i)];
  return x;
}

}  // namespace

Problem load_problem(const std::string& path) {
  Problem p;
  p.scene = collision::load_scene(path);  // validates the file and the obstacles
  const YAML::Node root = YAML::LoadFile(path);
  const Ctx c{path};
  const YAML::Node pr = root["problem"];
  if (!pr || !pr.IsMap()) c.fail(root, "missing 'problem' section");
  if (const YAML::Node w = pr["wire"]) {
    if (w["c"]) {
      const auto v = c.list(w["c"], 3, "wire.c");
      p.wire.c = Vec3(v[0], v[1], v[2]);
    }
    if (w["L"]) p.wire.L = c.number(w["L"], "wire.L");
    if (w["radius"]) p.wire.radius = c.number(w["radius"], "wire.radius");
  }
  if (!(p.wire.c.minCoeff() > 0.0 && p.wire.L > 0.0 && p.wire.radius > 0.0)) {
    c.fail(pr, "wire stiffness, length and radius must be > 0");
  }
  auto wrench = [&](const char* si, const char* hat) {
    if (pr[si] && pr[hat]) c.fail(pr, cat({"give '", si, "' or '", hat, "', not both"}));
    if (pr[si]) return vec6(c.list(pr[si], 6, si));
    if (!pr[hat]) c.fail(pr, cat({"missing '", si, "' (SI) or '", hat, "' (normalised)"}));
    const Vec6 x = vec6(c.list(pr[hat], 6, hat));
    Vec6 a;  // denormalise (rod/metric.hpp): τ = τ̂ c2/L, f = f̂ c2/L²
    a.head<3>() = x.head<3>() * (p.wire.c(1) / p.wire.L);
    a.tail<3>() = x.tail<3>() * (p.wire.c(1) / (p.wire.L * p.wire.L));
    return a;
  };
  p.start = wrench("start", "start_hat");
  p.goal = wrench("goal", "goal_hat");
  if (pr["margin"]) p.config.collision_margin = c.number(pr["margin"], "margin");
  if (const YAML::Node ws = pr["workspace"]) {
    const std::string type = ws["type"] ? ws["type"].Scalar() : "";
    if (ws["centre"]) {
      const auto v = c.list(ws["centre"], 3, "workspace.centre");
      p.config.workspace.centre = Vec3(v[0], v[1], v[2]);
    }
    if (type == "sphere") {
      p.config.workspace.kind = Workspace::Kind::kSphere;
      if (!ws["radius"]) c.fail(ws, "workspace sphere needs 'radius'");
      p.config.workspace.radius = c.number(ws["radius"], "workspace.radius");
    } else if (type == "box") {
      p.config.workspace.kind = Workspace::Kind::kBox;
      if (!ws["half_extents"]) c.fail(ws, "workspace box needs 'half_extents'");
      const auto v = c.list(ws["half_extents"], 3, "workspace.half_extents");
      p.config.workspace.half_extents = Vec3(v[0], v[1], v[2]);
    } else {
      c.fail(ws, "workspace type must be 'sphere' or 'box'");
    }
  }
  if (auto err = p.config.validate()) c.fail(pr, *err);
  return p;
}

}  // namespace ftwire::planning
