#include "ftwire/identification/persistence.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace ftwire::identification {
namespace {

using nlohmann::json;
constexpr const char* kFormat = "ftwire-identification-state";
constexpr int kVersion = 1;

// Non-finite doubles have no JSON form: written as null (or "-inf") and read back as ±∞.
json num(double x) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x)) return nullptr;
  return x > 0 ? json("inf") : json("-inf");
}
double num(const json& j) {
  if (j.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    throw std::runtime_error("bad number '" + s + "'");
  }
  return j.get<double>();
}
template <typename V>
json vec(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(num(v[i]));
  return a;
}
Eigen::VectorXd vec(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = num(j[i]);
  return v;
}
template <int N>
Eigen::Matrix<double, N, 1> fixed(const json& j, const char* what) {
  if (!j.is_array() || static_cast<int>(j.size()) != N) {
    throw std::runtime_error(std::string(what) + ": expected " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = num(j[static_cast<std::size_t>(i)]);
  return v;
}
// Reads key into out if present (config fields are all optional on input).
template <typename T>
void opt(const json& j, const char* key, T& out) {
  if (j.contains(key)) out = j.at(key).get<T>();
}
void optd(const json& j, const char* key, double& out) {
  if (j.contains(key)) out = num(j.at(key));
}

const char* to_string(CostKind k) { return k == CostKind::kDifferential ? "differential" : "absolute"; }
const char* to_string(WrenchOffset o) {
  return o == WrenchOffset::kConstant ? "constant" : o == WrenchOffset::kLinear ? "linear" : "none";
}
const char* to_string(JacobianPoint p) { return p == JacobianPoint::kMidpoint ? "midpoint" : "start"; }

json config_json(const EstimatorConfig& c) {
  return {
      {"bounds",
       {{"c_min", vec(c.bounds.c_min)},
        {"c_max", vec(c.bounds.c_max)},
        {"L_min", c.bounds.L_min},
        {"L_max", c.bounds.L_max}}},
      {"round", c.round},
      {"cost",
       {{"kind", to_string(c.cost.kind)},
        {"jacobian_point", to_string(c.cost.jacobian_point)},
        {"length_scale_m", c.cost.length_scale_m},
        {"integrator_steps", c.cost.integrator_steps},
        {"wrench_offset", to_string(c.cost.wrench_offset)},
        {"noise",
         {{"enabled", c.cost.noise.enabled},
          {"torque_Nm", c.cost.noise.torque_Nm},
          {"force_N", c.cost.noise.force_N},
          {"rotation_rad", c.cost.noise.rotation_rad},
          {"translation_m", c.cost.noise.translation_m},
          {"huber_delta", c.cost.noise.huber_delta}}},
        {"gravity",
         {{"enabled", c.cost.gravity.enabled},
          {"line_density_kg_m", c.cost.gravity.line_density_kg_m},
          {"gravity_base", vec(c.cost.gravity.gravity_base)},
          {"steps", c.cost.gravity.steps}}}}},
      {"pso",
       {{"particles", c.pso.particles},
        {"iterations_per_update", c.pso.iterations_per_update},
        {"initial_iterations", c.pso.initial_iterations},
        {"grid_c", c.pso.grid_c},
        {"grid_L", c.pso.grid_L},
        {"inertia", c.pso.inertia},
        {"cognitive", c.pso.cognitive},
        {"social", c.pso.social},
        {"max_velocity", c.pso.max_velocity},
        {"stagnation_limit", c.pso.stagnation_limit},
        {"improvement", c.pso.improvement}}},
      {"lm",
       {{"max_iterations", c.lm.max_iterations},
        {"initial_lambda", c.lm.initial_lambda},
        {"step_tolerance", c.lm.step_tolerance},
        {"cost_tolerance", c.lm.cost_tolerance},
        {"gradient_tolerance", c.lm.gradient_tolerance},
        {"fd_step", c.lm.fd_step},
        {"starts", c.lm.starts},
        {"escalation_chi2", c.lm.escalation_chi2}}},
      {"data",
       {{"min_samples", c.data.min_samples},
        {"min_distinct_poses", c.data.min_distinct_poses},
        {"min_pose_separation", c.data.min_pose_separation}}},
      {"convergence",
       {{"max_relative_sigma", c.convergence.max_relative_sigma},
        {"bound_margin", c.convergence.bound_margin},
        {"max_relative_change", c.convergence.max_relative_change},
        {"max_condition", c.convergence.max_condition},
        {"max_outlier_fraction", c.convergence.max_outlier_fraction}}},
      {"seed", c.seed},
      {"max_samples", c.max_samples},
  };
}

EstimatorConfig config_from(const json& j) {
  EstimatorConfig c;
  if (!j.is_object()) throw std::runtime_error("config: expected an object");
  if (j.contains("bounds")) {
    const json& b = j.at("bounds");
    if (b.contains("c_min")) c.bounds.c_min = fixed<3>(b.at("c_min"), "bounds.c_min");
    if (b.contains("c_max")) c.bounds.c_max = fixed<3>(b.at("c_max"), "bounds.c_max");
    optd(b, "L_min", c.bounds.L_min);
    optd(b, "L_max", c.bounds.L_max);
  }
  opt(j, "round", c.round);
  if (j.contains("cost")) {
    const json& k = j.at("cost");
    if (k.contains("kind")) {
      const std::string s = k.at("kind").get<std::string>();
      if (s == "differential") {
        c.cost.kind = CostKind::kDifferential;
      } else if (s == "absolute") {
        c.cost.kind = CostKind::kAbsolute;
      } else {
        throw std::runtime_error("cost.kind: expected 'differential' or 'absolute', got '" + s + "'");
      }
    }
    if (k.contains("jacobian_point")) {
      const std::string s = k.at("jacobian_point").get<std::string>();
      if (s == "midpoint") {
        c.cost.jacobian_point = JacobianPoint::kMidpoint;
      } else if (s == "start") {
        c.cost.jacobian_point = JacobianPoint::kStart;
      } else {
        throw std::runtime_error("cost.jacobian_point: expected 'midpoint' or 'start', got '" + s + "'");
      }
    }
    optd(k, "length_scale_m", c.cost.length_scale_m);
    opt(k, "integrator_steps", c.cost.integrator_steps);
    if (k.contains("wrench_offset")) {
      const std::string s = k.at("wrench_offset").get<std::string>();
      if (s == "none") {
        c.cost.wrench_offset = WrenchOffset::kNone;
      } else if (s == "constant") {
        c.cost.wrench_offset = WrenchOffset::kConstant;
      } else if (s == "linear") {
        c.cost.wrench_offset = WrenchOffset::kLinear;
      } else {
        throw std::runtime_error("cost.wrench_offset: expected 'none', 'constant' or 'linear', got '" + s +
                                 "'");
      }
    }
    if (k.contains("noise")) {
      const json& g = k.at("noise");
      if (!g.is_object()) throw std::runtime_error("cost.noise: expected an object");
      opt(g, "enabled", c.cost.noise.enabled);
      optd(g, "torque_Nm", c.cost.noise.torque_Nm);
      optd(g, "force_N", c.cost.noise.force_N);
      optd(g, "rotation_rad", c.cost.noise.rotation_rad);
      optd(g, "translation_m", c.cost.noise.translation_m);
      optd(g, "huber_delta", c.cost.noise.huber_delta);
    }
    if (k.contains("gravity")) {
      const json& g = k.at("gravity");
      if (!g.is_object()) throw std::runtime_error("cost.gravity: expected an object");
      opt(g, "enabled", c.cost.gravity.enabled);
      optd(g, "line_density_kg_m", c.cost.gravity.line_density_kg_m);
      if (g.contains("gravity_base"))
        c.cost.gravity.gravity_base = fixed<3>(g.at("gravity_base"), "cost.gravity.gravity_base");
      opt(g, "steps", c.cost.gravity.steps);
    }
  }
  if (j.contains("pso")) {
    const json& p = j.at("pso");
    opt(p, "particles", c.pso.particles);
    opt(p, "iterations_per_update", c.pso.iterations_per_update);
    opt(p, "initial_iterations", c.pso.initial_iterations);
    opt(p, "grid_c", c.pso.grid_c);
    opt(p, "grid_L", c.pso.grid_L);
    optd(p, "inertia", c.pso.inertia);
    optd(p, "cognitive", c.pso.cognitive);
    optd(p, "social", c.pso.social);
    optd(p, "max_velocity", c.pso.max_velocity);
    opt(p, "stagnation_limit", c.pso.stagnation_limit);
    optd(p, "improvement", c.pso.improvement);
  }
  if (j.contains("lm")) {
    const json& l = j.at("lm");
    opt(l, "max_iterations", c.lm.max_iterations);
    optd(l, "initial_lambda", c.lm.initial_lambda);
    optd(l, "step_tolerance", c.lm.step_tolerance);
    optd(l, "cost_tolerance", c.lm.cost_tolerance);
    optd(l, "gradient_tolerance", c.lm.gradient_tolerance);
    optd(l, "fd_step", c.lm.fd_step);
    opt(l, "starts", c.lm.starts);
    optd(l, "escalation_chi2", c.lm.escalation_chi2);
  }
  if (j.contains("data")) {
    const json& d = j.at("data");
    opt(d, "min_samples", c.data.min_samples);
    opt(d, "min_distinct_poses", c.data.min_distinct_poses);
    optd(d, "min_pose_separation", c.data.min_pose_separation);
  }
  if (j.contains("convergence")) {
    const json& v = j.at("convergence");
    optd(v, "max_relative_sigma", c.convergence.max_relative_sigma);
    optd(v, "bound_margin", c.convergence.bound_margin);
    optd(v, "max_relative_change", c.convergence.max_relative_change);
    optd(v, "max_condition", c.convergence.max_condition);
    optd(v, "max_outlier_fraction", c.convergence.max_outlier_fraction);
  }
  opt(j, "seed", c.seed);
  opt(j, "max_samples", c.max_samples);
  return c;
}

json sample_json(const Sample& s) {
  const Mat3 R = s.b.linear();
  json rot = json::array();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) rot.push_back(R(i, k));
  }
  json j = {{"t", s.t}, {"a", vec(s.a)}, {"p", vec(Vec3(s.b.translation()))}, {"R", rot}};
  if (s.gravity_base) j["g"] = vec(*s.gravity_base);
  return j;
}

Sample sample_from(const json& j) {
  Sample s;
  s.t = num(j.at("t"));
  s.a = fixed<6>(j.at("a"), "sample.a");
  const Vec3 p = fixed<3>(j.at("p"), "sample.p");
  const Eigen::Matrix<double, 9, 1> r = fixed<9>(j.at("R"), "sample.R");
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) R(i, k) = r[3 * i + k];
  }
  s.b = Pose::Identity();
  s.b.linear() = R;
  s.b.translation() = p;
  if (j.contains("g")) s.gravity_base = fixed<3>(j.at("g"), "sample.g");
  return s;
}

json estimate_json(const Estimate& e) {
  return {{"status", std::string(to_string(e.status))},
          {"message", e.message},
          {"c", vec(e.c)},
          {"L", num(e.L)},
          {"sigma_c", vec(e.sigma_c)},
          {"sigma_L", num(e.sigma_L)},
          {"converged", e.converged},
          {"cost", num(e.cost)},
          {"rms", num(e.rms)},
          {"outliers", e.outliers},
          {"condition", num(e.condition)},
          {"lm_converged", e.lm_converged},
          {"lm_iterations", e.lm_iterations},
          {"samples", e.samples},
          {"distinct_poses", e.distinct_poses},
          {"update", e.update},
          {"reseeded", e.reseeded},
          {"seconds", num(e.seconds)}};
}

Estimate estimate_from(const json& j) {
  Estimate e;
  const std::string st = j.at("status").get<std::string>();
  if (!from_string(st, e.status)) throw std::runtime_error("estimate: unknown status '" + st + "'");
  e.message = j.at("message").get<std::string>();
  e.c = fixed<3>(j.at("c"), "estimate.c");
  e.L = num(j.at("L"));
  e.sigma_c = fixed<3>(j.at("sigma_c"), "estimate.sigma_c");
  e.sigma_L = num(j.at("sigma_L"));
  e.converged = j.at("converged").get<bool>();
  e.cost = num(j.at("cost"));
  e.rms = num(j.at("rms"));
  if (j.contains("outliers")) e.outliers = j.at("outliers").get<int>();
  e.condition = num(j.at("condition"));
  e.lm_converged = j.at("lm_converged").get<bool>();
  e.lm_iterations = j.at("lm_iterations").get<int>();
  e.samples = j.at("samples").get<int>();
  e.distinct_poses = j.at("distinct_poses").get<int>();
  e.update = j.at("update").get<int>();
  e.reseeded = j.at("reseeded").get<int>();
  e.seconds = num(j.at("seconds"));
  return e;
}

}  // namespace

std::string to_json_text(const EstimatorState& s) {
  json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["config"] = config_json(s.config);
  j["samples"] = json::array();
  for (const Sample& x : s.samples) j["samples"].push_back(sample_json(x));
  j["particles"] = json::array();
  for (const Particle& p : s.particles) {
    j["particles"].push_back({{"x", vec(p.x)},
                              {"v", vec(p.v)},
                              {"best_x", vec(p.best_x)},
                              {"best_cost", num(p.best_cost)},
                              {"stagnant", p.stagnant}});
  }
  j["rng"] = json::array({s.rng[0], s.rng[1], s.rng[2], s.rng[3]});
  j["estimate"] = estimate_json(s.estimate);
  j["previous"] = estimate_json(s.previous);
  j["updates"] = s.updates;
  return j.dump(1);
}

EstimatorState from_json_text(const std::string& text) {
  try {
    const json j = json::parse(text);
    if (!j.is_object() || j.value("format", "") != kFormat) {
      throw std::runtime_error(std::string("not an identification state (format must be '") + kFormat + "')");
    }
    if (j.at("version").get<int>() != kVersion) {
      throw std::runtime_error("unsupported state version " + j.at("version").dump());
    }
    EstimatorState s;
    s.config = config_from(j.at("config"));
    for (const json& x : j.at("samples")) s.samples.push_back(sample_from(x));
    for (const json& x : j.at("particles")) {
      Particle p;
      p.x = vec(x.at("x"));
      p.v = vec(x.at("v"));
      p.best_x = vec(x.at("best_x"));
      p.best_cost = num(x.at("best_cost"));
      if (std::isnan(p.best_cost)) p.best_cost = std::numeric_limits<double>::infinity();
      p.stagnant = x.at("stagnant").get<int>();
      s.particles.push_back(std::move(p));
    }
    const json& r = j.at("rng");
    if (!r.is_array() || r.size() != 4) throw std::runtime_error("rng: expected 4 integers");
    for (std::size_t i = 0; i < 4; ++i) s.rng[i] = r[i].get<std::uint64_t>();
    s.estimate = estimate_from(j.at("estimate"));
    s.previous = estimate_from(j.at("previous"));
    s.updates = j.at("updates").get<int>();
    return s;
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed state: ") + e.what());
  }
}

std::string config_to_json_text(const EstimatorConfig& config) { return config_json(config).dump(2); }

EstimatorConfig config_from_json_text(const std::string& text) {
  try {
    return config_from(json::parse(text));
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed config: ") + e.what());
  }
}

std::optional<std::string> save_state(const Estimator& estimator, const std::filesystem::path& file) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return tmp.string() + ": cannot open for writing";
    out << to_json_text(estimator.state()) << '\n';
    out.flush();
    if (!out) return tmp.string() + ": write failed";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) return file.string() + ": cannot replace: " + ec.message();
  return std::nullopt;
}

LoadResult load_state(const std::filesystem::path& file) {
  LoadResult res;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    res.error = file.string() + ": cannot open";
    return res;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  try {
    res.estimator.emplace(from_json_text(ss.str()));
  } catch (const std::exception& e) {
    res.error = file.string() + ": " + e.what();
  }
  return res;
}

}  // namespace ftwire::identification
