/// `ftwire sim equilibrium`: the simulator's gravity-loaded wire on JSON lines (stdin → stdout,
/// in order). In: {"preset": name | "c": [3], "L": m, "rho_a": kg/m, "u_rest": [3] (optional),
/// "gravity": [3] (world, m/s², default (0, 0, −9.80665)), "base": 4×4 world pose of the base
/// wire frame (default identity), "b": 4×4 tip pose in the base wire frame, "seed": [6]
/// (optional, base frame), "points": m (default 50)}; preset values are overridden by explicit
/// keys. Out: {"a": [6] (base frame, wrench on the base gripper, torque first), "points":
/// [[x, y, z]…] (m points, base frame, t_k = k·L/(m−1)), "stable": bool, "residual": x}. Without
/// a seed the solve starts from the gravity-free solution (common/sim equilibrium.hpp,
/// solve_cold). A bad line (including one that is not UTF-8) is answered by {"error": "..."} and
/// makes the exit code 2 once all lines are answered (json_requests.hpp).
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "ftwire/sim/equilibrium.hpp"
#include "ftwire/sim/presets.hpp"
#include "json_lines.hpp"
#include "json_requests.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::json;
using sim::Mat4;
using sim::Pose;
using sim::Vec3;
using sim::Vec6;

Pose pose(const json& in, const char* key) {
  const Mat4 T = json_matrix4(in, key);
  const sim::Mat3 R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - sim::Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0.0)
    throw std::invalid_argument(std::string("\"") + key + "\" is not a rigid transform");
  Pose P = Pose::Identity();
  P.matrix() = T;
  return P;
}

sim::Wire wire(const json& in) {
  sim::Wire w;
  w.rho_a = -1.0;  // must come from the preset or the line
  if (in.contains("preset")) {
    if (!in.at("preset").is_string()) throw std::invalid_argument("\"preset\" must be a string");
    w = sim::preset(in.at("preset").get<std::string>());
  } else {
    for (const char* k : {"c", "L", "rho_a"})
      if (!in.contains(k))
        throw std::invalid_argument(std::string("missing \"") + k + "\" (or give \"preset\")");
  }
  if (in.contains("c")) w.c = json_vector<3>(in, "c");
  if (in.contains("L")) w.L = json_number(in.at("L"), "L");
  if (in.contains("rho_a")) w.rho_a = json_number(in.at("rho_a"), "rho_a");
  if (in.contains("u_rest")) w.u_rest = json_vector<3>(in, "u_rest");
  if (in.contains("radius")) w.radius = json_number(in.at("radius"), "radius");
  if (auto e = w.validate()) throw std::invalid_argument(*e);
  return w;
}

json equilibrium(const json& in) {
  static const char* known[] = {"preset",  "c",    "L", "rho_a", "u_rest", "radius",
                                "gravity", "base", "b", "seed",  "points"};
  for (const auto& [k, v] : in.items()) {
    bool ok = false;
    for (const char* n : known) ok = ok || k == n;
    if (!ok) throw std::invalid_argument("unknown key \"" + k + "\"");
  }
  const sim::Wire w = wire(in);
  const Vec3 g_world =
      in.contains("gravity") ? Vec3(json_vector<3>(in, "gravity")) : Vec3(0, 0, -sim::kStandardGravity);
  const Pose base = in.contains("base") ? pose(in, "base") : Pose::Identity();
  if (!in.contains("b")) throw std::invalid_argument("missing \"b\"");
  const Pose b = pose(in, "b");
  const int m = json_int_in(in, "points", 2, 100000, 50);
  if (b.translation().norm() > w.L)
    throw std::invalid_argument("\"b\" is farther from the base than the wire length");
  const Vec3 g = rod::gravity_in_base(base, g_world);
  sim::Equilibrium e;
  if (in.contains("seed")) {
    const Vec6 seed = json_vector<6>(in, "seed");
    e = sim::solve_equilibrium(w, g, b, seed);
    if (!e.converged) {  // fall back: gravity homotopy from the gravity-free solution near the seed
      const sim::Equilibrium f = sim::solve_equilibrium(w, Vec3::Zero(), b, seed);
      if (f.converged) e = sim::add_gravity(w, g, b, f.a);
    }
  } else {
    e = sim::solve_cold(w, g, b);
  }
  if (!e.converged) throw std::runtime_error("no equilibrium found: " + e.error);
  rod::ForwardOptions o = w.model_options(g);
  o.points = m;
  const rod::ForwardResult r = rod::forward(w.params(), e.a, o);
  if (!r.ok) throw std::runtime_error(r.error);
  json out;
  out["a"] = json::array();
  for (int i = 0; i < 6; ++i) out["a"].push_back(e.a(i));
  out["points"] = json::array();
  for (const Vec3& p : r.points) out["points"].push_back({p(0), p(1), p(2)});
  out["stable"] = r.stable;
  out["residual"] = sim::pose_residual(w, b, r.tip);
  return out;
}

std::function<int()> setup_sim(CLI::App& app) {
  app.description(
      "Simulated world (gravity-loaded wire) on JSON lines: equilibrium (schema: common/sim/README.md)");
  app.require_subcommand(1);
  auto* eq = app.add_subcommand("equilibrium", "tip pose b (+ wire, gravity, base) -> a, shape, stability");
  return [eq]() -> int { return eq->parsed() ? serve_json_lines(sim_handler(eq->get_name())) : 1; };
}

}  // namespace

JsonHandler sim_handler(std::string_view sub) {
  if (sub == "equilibrium") return &equilibrium;
  return {};
}

FTWIRE_COMMAND("sim", setup_sim);

}  // namespace ftwire::cli
