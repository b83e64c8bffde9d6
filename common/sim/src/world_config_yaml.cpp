#include "ftwire/sim/world_config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "ftwire/sim/presets.hpp"

namespace ftwire::sim {
namespace {

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ConfigError(source_ + ": " + key + ": " + what);
  }

  [[noreturn]] void fail_plain(const std::string& what) const { throw ConfigError(source_ + ": " + what); }

  /// Throws on keys of `node` (a map) not in `allowed`.
  void keys(const YAML::Node& node, const std::string& prefix, const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(prefix.empty() ? "<top>" : prefix, "expected a map");
    for (const auto& kv : node) {
      const auto k = kv.first.as<std::string>();
      if (!allowed.count(k)) throw ConfigError(source_ + ": unknown key '" + join(prefix, k) + "'");
    }
  }

  static std::string join(const std::string& prefix, const std::string& k) {
    return prefix.empty() ? k : prefix + "." + k;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(key, "expected a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
  }
  int integer(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<int>();
    } catch (const YAML::Exception&) {
      fail(key, "expected an integer");
    }
  }
  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(key, "expected a string");
    return n.as<std::string>();
  }
  Eigen::VectorXd vec(const YAML::Node& n, const std::string& key, int size) const {
    if (!n.IsSequence() || (size > 0 && static_cast<int>(n.size()) != size)) {
      std::ostringstream os;
      os << "expected a list of " << (size > 0 ? std::to_string(size) + " " : "") << "numbers";
      fail(key, os.str());
    }
    Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
    for (std::size_t i = 0; i < n.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(n[i], key);
    return v;
  }
  Mat6 mat6(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 6) fail(key, "expected 6 rows of 6 numbers");
    Mat6 M;
    for (std::size_t i = 0; i < 6; ++i) M.row(static_cast<Eigen::Index>(i)) = vec(n[i], key, 6).transpose();
    return M;
  }
  Pose pose(const YAML::Node& n, const std::string& key) const {
    if (n.IsSequence()) {
      if (n.size() != 4) fail(key, "expected a 4×4 matrix (4 rows) or {position, rpy}");
      Mat4 T;
      for (std::size_t i = 0; i < 4; ++i) T.row(static_cast<Eigen::Index>(i)) = vec(n[i], key, 4).transpose();
      const Mat3 R = T.topLeftCorner<3, 3>();
      if ((R.transpose() * R - Mat3::Identity()).norm() > 1e-6 || R.determinant() < 0 ||
          (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
        fail(key, "not a rigid transform");
      Pose P = Pose::Identity();
      P.matrix() = T;
      return P;
    }
    keys(n, key, {"position", "rpy", "matrix"});
    if (n["matrix"]) return pose(n["matrix"], join(key, "matrix"));
    Pose P = Pose::Identity();
    if (n["position"]) P.translation() = vec(n["position"], join(key, "position"), 3);
    if (n["rpy"]) {
      const Eigen::VectorXd r = vec(n["rpy"], join(key, "rpy"), 3);
      P.linear() = (Eigen::AngleAxisd(r(2), Vec3::UnitZ()) * Eigen::AngleAxisd(r(1), Vec3::UnitY()) *
                    Eigen::AngleAxisd(r(0), Vec3::UnitX()))
                       .toRotationMatrix();
    }
    return P;
  }

 private:
  std::string source_;
};

WorldConfig parse(const YAML::Node& root, const Reader& rd) {
  WorldConfig c = WorldConfig::from_preset("nitinol-2mm-820");
  if (!root || root.IsNull()) return c;
  rd.keys(root, "",
          {"seed", "wire", "gravity", "base", "initial_b", "initial_a", "rod_steps", "truth_points",
           "continuation", "sensor", "mocap", "arm", "contact"});
  if (root["seed"]) {
    try {
      c.seed = root["seed"].as<std::uint64_t>();
    } catch (const YAML::Exception&) {
      rd.fail("seed", "expected a non-negative integer");
    }
  }
  if (const auto w = root["wire"]) {
    rd.keys(w, "wire", {"preset", "c", "L", "rho_a", "u_rest", "radius"});
    if (w["preset"]) {
      c.preset = rd.text(w["preset"], "wire.preset");
      try {
        c.wire = preset(c.preset);
      } catch (const std::invalid_argument& e) {
        rd.fail("wire.preset", e.what());
      }
    } else {
      c.preset.clear();
    }
    if (w["c"]) c.wire.c = rd.vec(w["c"], "wire.c", 3);
    if (w["L"]) c.wire.L = rd.number(w["L"], "wire.L");
    if (w["rho_a"]) c.wire.rho_a = rd.number(w["rho_a"], "wire.rho_a");
    if (w["u_rest"]) c.wire.u_rest = rd.vec(w["u_rest"], "wire.u_rest", 3);
    if (w["radius"]) c.wire.radius = rd.number(w["radius"], "wire.radius");
    if (auto e = c.wire.validate()) rd.fail_plain(*e);
  }
  if (root["gravity"]) c.gravity = rd.vec(root["gravity"], "gravity", 3);
  if (root["base"]) c.base_in_world = rd.pose(root["base"], "base");
  if (root["initial_b"]) c.initial_b = rd.pose(root["initial_b"], "initial_b");
  if (root["initial_a"]) c.initial_a = Vec6(rd.vec(root["initial_a"], "initial_a", 6));
  if (root["rod_steps"]) c.rod_steps = rd.integer(root["rod_steps"], "rod_steps");
  if (root["truth_points"]) c.truth_points = rd.integer(root["truth_points"], "truth_points");
  if (const auto n = root["continuation"]) {
    rd.keys(
        n, "continuation",
        {"max_rotation", "max_translation", "max_halvings", "jump_tolerance", "tolerance", "random_starts"});
    auto& o = c.continuation;
    if (n["max_rotation"]) o.max_rotation = rd.number(n["max_rotation"], "continuation.max_rotation");
    if (n["max_translation"])
      o.max_translation = rd.number(n["max_translation"], "continuation.max_translation");
    if (n["max_halvings"]) o.max_halvings = rd.integer(n["max_halvings"], "continuation.max_halvings");
    if (n["jump_tolerance"]) o.jump_tolerance = rd.number(n["jump_tolerance"], "continuation.jump_tolerance");
    if (n["tolerance"]) o.solve.tolerance = rd.number(n["tolerance"], "continuation.tolerance");
    if (n["random_starts"])
      o.snap.random_starts = rd.integer(n["random_starts"], "continuation.random_starts");
  }
  if (const auto n = root["sensor"]) {
    rd.keys(n, "sensor",
            {"rate_hz", "noise_std", "bias", "drift_std", "quadratic", "range", "spike_probability",
             "spike_std", "gripper_mass", "gripper_cog", "wire_in_sensor", "cross_talk", "calibration"});
    auto& s = c.sensor;
    if (n["rate_hz"]) s.rate_hz = rd.number(n["rate_hz"], "sensor.rate_hz");
    if (n["noise_std"]) s.noise_std = rd.vec(n["noise_std"], "sensor.noise_std", 6);
    if (n["bias"]) s.bias = rd.vec(n["bias"], "sensor.bias", 6);
    if (n["drift_std"]) s.drift_std = rd.vec(n["drift_std"], "sensor.drift_std", 6);
    if (n["quadratic"]) s.quadratic = rd.vec(n["quadratic"], "sensor.quadratic", 6);
    if (n["range"]) s.range = rd.vec(n["range"], "sensor.range", 6);
    if (n["spike_probability"])
      s.spike_probability = rd.number(n["spike_probability"], "sensor.spike_probability");
    if (n["spike_std"]) s.spike_std = rd.vec(n["spike_std"], "sensor.spike_std", 6);
    if (n["gripper_mass"]) s.gripper_mass = rd.number(n["gripper_mass"], "sensor.gripper_mass");
    if (n["gripper_cog"]) s.gripper_cog = rd.vec(n["gripper_cog"], "sensor.gripper_cog", 3);
    if (n["wire_in_sensor"]) s.wire_in_sensor = rd.pose(n["wire_in_sensor"], "sensor.wire_in_sensor");
    if (n["cross_talk"]) s.cross_talk = rd.mat6(n["cross_talk"], "sensor.cross_talk");
    if (n["calibration"] && rd.boolean(n["calibration"], "sensor.calibration")) s = s.calibration();
    if (auto e = s.validate()) rd.fail_plain(*e);
  }
  if (const auto n = root["mocap"]) {
    rd.keys(n, "mocap",
            {"markers", "arc_fractions", "noise_std", "occlusion_probability", "rate_hz", "shuffle"});
    auto& m = c.mocap;
    if (n["markers"]) m.markers = rd.integer(n["markers"], "mocap.markers");
    if (n["arc_fractions"]) {
      const Eigen::VectorXd v = rd.vec(n["arc_fractions"], "mocap.arc_fractions", 0);
      m.arc_fractions.assign(v.data(), v.data() + v.size());
    }
    if (n["noise_std"]) m.noise_std = rd.number(n["noise_std"], "mocap.noise_std");
    if (n["occlusion_probability"])
      m.occlusion_probability = rd.number(n["occlusion_probability"], "mocap.occlusion_probability");
    if (n["rate_hz"]) m.rate_hz = rd.number(n["rate_hz"], "mocap.rate_hz");
    if (n["shuffle"]) m.shuffle = rd.boolean(n["shuffle"], "mocap.shuffle");
    if (auto e = m.validate()) rd.fail_plain(*e);
  }
  if (const auto n = root["arm"]) {
    rd.keys(n, "arm",
            {"max_linear_speed", "max_angular_speed", "position_noise_std", "rotation_noise_std_deg",
             "workspace_min", "workspace_max", "max_reach", "noise_model", "noise_correlation_m",
             "noise_correlation_deg"});
    auto& a = c.arm;
    if (n["max_linear_speed"]) a.max_linear_speed = rd.number(n["max_linear_speed"], "arm.max_linear_speed");
    if (n["max_angular_speed"])
      a.max_angular_speed = rd.number(n["max_angular_speed"], "arm.max_angular_speed");
    if (n["position_noise_std"])
      a.position_noise_std = rd.number(n["position_noise_std"], "arm.position_noise_std");
    if (n["rotation_noise_std_deg"])
      a.rotation_noise_std =
          rd.number(n["rotation_noise_std_deg"], "arm.rotation_noise_std_deg") * std::numbers::pi / 180;
    if (n["workspace_min"]) a.workspace_min = rd.vec(n["workspace_min"], "arm.workspace_min", 3);
    if (n["workspace_max"]) a.workspace_max = rd.vec(n["workspace_max"], "arm.workspace_max", 3);
    if (n["max_reach"]) a.max_reach = rd.number(n["max_reach"], "arm.max_reach");
    if (n["noise_model"]) {
      const std::string m = rd.text(n["noise_model"], "arm.noise_model");
      if (m == "per_command") {
        a.noise_model = ArmNoiseModel::kPerCommand;
      } else if (m == "pose_field") {
        a.noise_model = ArmNoiseModel::kPoseField;
      } else {
        rd.fail_plain("arm.noise_model: must be per_command or pose_field (got '" + m + "')");
      }
    }
    if (n["noise_correlation_m"])
      a.noise_correlation_m = rd.number(n["noise_correlation_m"], "arm.noise_correlation_m");
    if (n["noise_correlation_deg"])
      a.noise_correlation_rad =
          rd.number(n["noise_correlation_deg"], "arm.noise_correlation_deg") * std::numbers::pi / 180;
    if (auto e = a.validate()) rd.fail_plain(*e);
  }
  if (const auto n = root["contact"]) {
    rd.keys(n, "contact", {"preload", "stiffness", "max_force", "margin"});
    auto& k = c.contact;
    if (n["preload"]) k.preload = rd.number(n["preload"], "contact.preload");
    if (n["stiffness"]) k.stiffness = rd.number(n["stiffness"], "contact.stiffness");
    if (n["max_force"]) k.max_force = rd.number(n["max_force"], "contact.max_force");
    if (n["margin"]) k.margin = rd.number(n["margin"], "contact.margin");
  }
  if (auto e = c.validate()) rd.fail_plain(*e);
  return c;
}

}  // namespace

WorldConfig parse_world_config(const std::string& yaml_text, const std::string& source) {
  Reader rd(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return parse(root, rd);
}

WorldConfig load_world_config(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot read the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_world_config(ss.str(), path);
}

}  // namespace ftwire::sim
