/// `ftwire model forward|shoot|fit`: the rod model on JSON lines (stdin → stdout, in order).
/// Schemas: common/rod/README.md. A bad line (including one that is not UTF-8) is answered by
/// {"error": "..."} and makes the exit code 2 once all lines are answered (json_requests.hpp).
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/shooting.hpp"
#include "json_lines.hpp"
#include "json_requests.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::json;
using rod::Mat6;
using rod::Pose;
using rod::Vec3;
using rod::Vec6;

rod::WireParams params(const json& in) {
  rod::WireParams p;
  p.c = json_vector<3>(in, "c");
  if (!in.contains("L")) throw std::invalid_argument("missing \"L\"");
  p.L = json_number(in.at("L"), "L");
  if (in.contains("u_rest")) p.u_rest = json_vector<3>(in, "u_rest");
  if (in.contains("radius")) p.radius = json_number(in.at("radius"), "radius");
  if (auto e = p.validate()) throw std::invalid_argument(*e);
  return p;
}

json matrix(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    rows.push_back(r);
  }
  return rows;
}

json vector_json(const Eigen::VectorXd& v) {
  json r = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) r.push_back(v(i));
  return r;
}

json do_forward(const json& in) {
  const rod::WireParams p = params(in);
  const Vec6 a = json_vector<6>(in, "a");
  rod::ForwardOptions o;
  o.points = json_int_in(in, "points", 2, 100000, o.points);
  if (in.contains("integrator")) {
    const json& j = in.at("integrator");
    const std::string s = j.is_string() ? j.get<std::string>() : "";
    if (s == "cvode") {
      o.integrator = rod::Integrator::kCvode;
    } else if (s == "lie_rk4") {
      o.integrator = rod::Integrator::kLieRk4;
    } else if (s != "lie_rk6") {
      throw std::invalid_argument("\"integrator\" must be \"lie_rk6\" (default), \"lie_rk4\" or \"cvode\"");
    }
  }
  if (rod::is_singular(p, a)) throw std::invalid_argument("a is in the singular set (a2, a3, a5, a6 ~ 0)");
  const rod::ForwardResult r = rod::forward(p, a, o);
  if (!r.ok) throw std::runtime_error(r.error);
  json out;
  json pts = json::array();
  for (const Vec3& x : r.points) pts.push_back({x.x(), x.y(), x.z()});
  out["points"] = pts;
  out["tip"] = matrix(r.tip.matrix());
  out["jacobian"] = matrix(r.jacobian);
  out["stable"] = r.stable;
  out["singular"] = r.singular;
  out["self_intersecting"] = r.self_intersecting;
  out["min_singular"] = r.min_singular;
  json cp = json::array();
  for (double t : r.conjugate_points) cp.push_back(t);
  out["conjugate_points"] = cp;
  return out;
}

json do_shoot(const json& in) {
  const rod::WireParams p = params(in);
  const Eigen::Matrix4d B = json_matrix4(in, "b");
  Pose b = Pose::Identity();
  b.matrix() = B;
  const Vec6 seed = json_vector<6>(in, "seed");
  if (rod::is_singular(p, seed))
    throw std::invalid_argument("seed is in the singular set (a2, a3, a5, a6 ~ 0)");
  const rod::ShootResult r = rod::shoot(p, b, seed);
  if (!r.converged && r.iterations == 0 && !r.error.empty() && r.residual == 0.0)
    throw std::runtime_error(r.error);
  json out;
  out["a"] = vector_json(r.a);
  out["residual"] = r.residual;
  out["iterations"] = r.iterations;
  out["stable"] = r.stable;
  out["converged"] = r.converged;
  if (!r.converged) out["message"] = r.error;
  return out;
}

json do_fit(const json& in) {
  const rod::WireParams p = params(in);
  if (!in.contains("markers") || !in.at("markers").is_array())
    throw std::invalid_argument("missing \"markers\"");
  std::vector<Vec3> m;
  for (const json& x : in.at("markers")) {
    if (!x.is_array() || x.size() != 3) throw std::invalid_argument("each marker must be [x, y, z]");
    m.emplace_back(json_number(x[0], "marker"), json_number(x[1], "marker"), json_number(x[2], "marker"));
  }
  if (m.size() < 2) throw std::invalid_argument("at least 2 markers are needed");
  rod::FitOptions o;
  if (in.contains("ordered")) {
    if (!in.at("ordered").is_boolean()) throw std::invalid_argument("\"ordered\" must be a boolean");
    o.ordered = in.at("ordered").get<bool>();
  }
  if (in.contains("seed")) o.seed = json_vector<6>(in, "seed");
  const rod::FitResult r = rod::fit_shape(p, m, o);
  if (!r.ok) throw std::runtime_error(r.error);
  json out;
  out["a"] = vector_json(r.a);
  out["rms"] = r.rms;
  out["iterations"] = r.iterations;
  out["seconds"] = r.seconds;
  return out;
}

std::function<int()> setup_model(CLI::App& app) {
  app.description("Kirchhoff rod model on JSON lines: forward | shoot | fit (schemas: common/rod/README.md)");
  app.require_subcommand(1);
  auto* fwd = app.add_subcommand("forward", "a -> shape, tip pose, Jacobian, stability");
  auto* sht = app.add_subcommand("shoot", "tip pose b + seed -> a (damped Newton)");
  auto* fit = app.add_subcommand("fit", "markers -> a (global stage + Levenberg-Marquardt)");
  return [fwd, sht, fit]() -> int {
    for (auto* sub : {fwd, sht, fit})
      if (sub->parsed()) return serve_json_lines(model_handler(sub->get_name()));
    return 1;
  };
}

}  // namespace

JsonHandler model_handler(std::string_view sub) {
  if (sub == "forward") return &do_forward;
  if (sub == "shoot") return &do_shoot;
  if (sub == "fit") return &do_fit;
  return {};
}

FTWIRE_COMMAND("model", setup_model);

}  // namespace ftwire::cli
