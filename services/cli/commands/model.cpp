/// `ftwire model forward|shoot|fit`: the rod model on JSON lines (stdin → stdout, in order).
/// Schemas: common/rod/README.md. A bad line is answered by {"error": "..."} and makes the
/// exit code 2 once all lines are answered.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/shooting.hpp"

namespace ftwire::cli {
namespace {

using nlohmann::json;
using rod::Mat6;
using rod::Pose;
using rod::Vec3;
using rod::Vec6;

double number(const json& j, const char* what) {
  if (!j.is_number()) throw std::invalid_argument(std::string(what) + " must be a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
  return x;
}

template <int N>
Eigen::Matrix<double, N, 1> vec(const json& in, const char* key) {
  if (!in.contains(key)) throw std::invalid_argument(std::string("missing \"") + key + "\"");
  const json& j = in.at(key);
  if (!j.is_array() || j.size() != N)
    throw std::invalid_argument(std::string("\"") + key + "\" must be an array of " + std::to_string(N) +
                                " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = number(j[static_cast<std::size_t>(i)], key);
  return v;
}

rod::WireParams params(const json& in) {
  rod::WireParams p;
  p.c = vec<3>(in, "c");
  if (!in.contains("L")) throw std::invalid_argument("missing \"L\"");
  p.L = number(in.at("L"), "L");
  if (in.contains("u_rest")) p.u_rest = vec<3>(in, "u_rest");
  if (in.contains("radius")) p.radius = number(in.at("radius"), "radius");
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
  const Vec6 a = vec<6>(in, "a");
  rod::ForwardOptions o;
  if (in.contains("points")) {
    if (!in.at("points").is_number_integer() || in.at("points").get<long>() < 2 ||
        in.at("points").get<long>() > 100000)
      throw std::invalid_argument("\"points\" must be an integer in [2, 100000]");
    o.points = in.at("points").get<int>();
  }
  if (in.contains("integrator")) {
    const std::string s = in.at("integrator").get<std::string>();
    if (s == "cvode") {
      o.integrator = rod::Integrator::kCvode;
    } else if (s != "lie_rk4") {
      throw std::invalid_argument("\"integrator\" must be \"lie_rk4\" or \"cvode\"");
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
  if (!in.contains("b") || !in.at("b").is_array() || in.at("b").size() != 4)
    throw std::invalid_argument("\"b\" must be a 4x4 array (row-major rows)");
  Eigen::Matrix4d B;
  for (int i = 0; i < 4; ++i) {
    const json& row = in.at("b")[static_cast<std::size_t>(i)];
    if (!row.is_array() || row.size() != 4) throw std::invalid_argument("\"b\" must be a 4x4 array");
    for (int j = 0; j < 4; ++j) B(i, j) = number(row[static_cast<std::size_t>(j)], "b");
  }
  if ((B.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw std::invalid_argument("\"b\" last row must be 0 0 0 1");
  Pose b = Pose::Identity();
  b.matrix() = B;
  const Vec6 seed = vec<6>(in, "seed");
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
    m.emplace_back(number(x[0], "marker"), number(x[1], "marker"), number(x[2], "marker"));
  }
  if (m.size() < 2) throw std::invalid_argument("at least 2 markers are needed");
  rod::FitOptions o;
  if (in.contains("ordered")) {
    if (!in.at("ordered").is_boolean()) throw std::invalid_argument("\"ordered\" must be a boolean");
    o.ordered = in.at("ordered").get<bool>();
  }
  if (in.contains("seed")) o.seed = vec<6>(in, "seed");
  const rod::FitResult r = rod::fit_shape(p, m, o);
  if (!r.ok) throw std::runtime_error(r.error);
  json out;
  out["a"] = vector_json(r.a);
  out["rms"] = r.rms;
  out["iterations"] = r.iterations;
  out["seconds"] = r.seconds;
  return out;
}

int run_lines(json (*handler)(const json&)) {
  std::string line;
  bool any_error = false;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json out;
    try {
      const json in = json::parse(line);
      if (!in.is_object()) throw std::invalid_argument("each line must be a JSON object");
      out = handler(in);
    } catch (const json::exception& e) {
      out = json{{"error", std::string("bad JSON: ") + e.what()}};
      any_error = true;
    } catch (const std::exception& e) {
      out = json{{"error", e.what()}};
      any_error = true;
    }
    std::cout << out.dump() << '\n' << std::flush;
  }
  return any_error ? 2 : 0;
}

std::function<int()> setup_model(CLI::App& app) {
  app.description("Kirchhoff rod model on JSON lines: forward | shoot | fit (schemas: common/rod/README.md)");
  app.require_subcommand(1);
  auto* fwd = app.add_subcommand("forward", "a -> shape, tip pose, Jacobian, stability");
  auto* sht = app.add_subcommand("shoot", "tip pose b + seed -> a (damped Newton)");
  auto* fit = app.add_subcommand("fit", "markers -> a (global stage + Levenberg-Marquardt)");
  return [fwd, sht, fit]() -> int {
    if (fwd->parsed()) return run_lines(&do_forward);
    if (sht->parsed()) return run_lines(&do_shoot);
    if (fit->parsed()) return run_lines(&do_fit);
    return 1;
  };
}

}  // namespace

FTWIRE_COMMAND("model", setup_model);

}  // namespace ftwire::cli
