#include "ftwire/sensing/pipeline_config.hpp"

#include <Eigen/Geometry>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace ftwire::sensing {
namespace {

/// Thrown inside this file only; converted to the returned error line.
struct KeyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw KeyError("sensing config: key '" + key + "': " + what);
}

/// For messages of the configs' validate(), which already name their key.
void check(const std::optional<std::string>& e) {
  if (e) throw KeyError("sensing config: " + *e);
}

void check_keys(const YAML::Node& n, const std::string& where, const std::set<std::string>& allowed) {
  if (!n.IsMap()) fail(where, "must be a mapping");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(where.empty() ? k : where + "." + k, "unknown key (expected one of: " + list + ")");
    }
  }
}

double get_double(const YAML::Node& n, const std::string& key) {
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
}

bool get_bool(const YAML::Node& n, const std::string& key) {
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

int get_int(const YAML::Node& n, const std::string& key) {
  try {
    return n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "must be an integer");
  }
}

std::string get_string(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(key, "must be a string");
  return n.as<std::string>();
}

Eigen::VectorXd get_vec(const YAML::Node& n, const std::string& key, int size) {
  if (!n.IsSequence() || static_cast<int>(n.size()) != size)
    fail(key, "must be a list of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i)
    v(i) = get_double(n[static_cast<std::size_t>(i)], key + "[" + std::to_string(i) + "]");
  if (!v.allFinite()) fail(key, "must be finite");
  return v;
}

Eigen::MatrixXd get_mat(const YAML::Node& n, const std::string& key, int size) {
  if (!n.IsSequence() || static_cast<int>(n.size()) != size)
    fail(key, "must be " + std::to_string(size) + " rows of " + std::to_string(size) + " numbers");
  Eigen::MatrixXd m(size, size);
  for (int r = 0; r < size; ++r)
    m.row(r) = get_vec(n[static_cast<std::size_t>(r)], key + "[" + std::to_string(r) + "]", size).transpose();
  return m;
}

void parse_tare(const YAML::Node& n, TareConfig& c) {
  check_keys(n, "tare", {"samples", "bias"});
  if (n["samples"]) c.samples = get_int(n["samples"], "tare.samples");
  if (n["bias"]) c.bias = get_vec(n["bias"], "tare.bias", 6);
  check(c.validate());
}

void parse_gravity(const YAML::Node& n, GravityConfig& c) {
  check_keys(n, "gravity", {"enabled", "mass_kg", "cog_m", "gravity_mps2"});
  c.enabled = true;  // a gravity section switches it on unless it says otherwise
  if (n["enabled"]) c.enabled = get_bool(n["enabled"], "gravity.enabled");
  if (n["mass_kg"]) c.mass_kg = get_double(n["mass_kg"], "gravity.mass_kg");
  if (n["cog_m"]) c.cog_m = get_vec(n["cog_m"], "gravity.cog_m", 3);
  if (n["gravity_mps2"]) c.gravity_world = get_vec(n["gravity_mps2"], "gravity.gravity_mps2", 3);
  if (c.mass_kg < 0.0) fail("gravity.mass_kg", "must be >= 0");
}

void parse_frame(const YAML::Node& n, FrameTransformConfig& c) {
  check_keys(n, "frame", {"preset", "rotation_matrix", "rotation_quat_wxyz", "rotation_rpy_rad", "offset_m"});
  if (n["preset"]) {
    const std::string p = get_string(n["preset"], "frame.preset");
    if (p == "reference_hardware")
      c = FrameTransformConfig::reference_hardware();
    else if (p == "identity")
      c = FrameTransformConfig{};
    else
      fail("frame.preset", "must be identity or reference_hardware (got '" + p + "')");
  }
  const int rotations =
      (n["rotation_matrix"] ? 1 : 0) + (n["rotation_quat_wxyz"] ? 1 : 0) + (n["rotation_rpy_rad"] ? 1 : 0);
  if (rotations > 1) fail("frame", "give only one of rotation_matrix, rotation_quat_wxyz, rotation_rpy_rad");
  if (n["rotation_matrix"]) {
    c.R_wire_sensor = get_mat(n["rotation_matrix"], "frame.rotation_matrix", 3);
    const double orth = (c.R_wire_sensor.transpose() * c.R_wire_sensor - Mat3::Identity()).norm();
    if (orth > 1e-6 || c.R_wire_sensor.determinant() <= 0.0)
      fail("frame.rotation_matrix", "is not a proper rotation");
  }
  if (n["rotation_quat_wxyz"]) {
    const Eigen::VectorXd q = get_vec(n["rotation_quat_wxyz"], "frame.rotation_quat_wxyz", 4);
    if (std::abs(q.norm() - 1.0) > 1e-6) fail("frame.rotation_quat_wxyz", "must be a unit quaternion");
    c.R_wire_sensor = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).toRotationMatrix();
  }
  if (n["rotation_rpy_rad"]) {
    const Eigen::VectorXd r = get_vec(n["rotation_rpy_rad"], "frame.rotation_rpy_rad", 3);
    // R = Rz(yaw) · Ry(pitch) · Rx(roll)
    c.R_wire_sensor = (Eigen::AngleAxisd(r(2), Vec3::UnitZ()) * Eigen::AngleAxisd(r(1), Vec3::UnitY()) *
                       Eigen::AngleAxisd(r(0), Vec3::UnitX()))
                          .toRotationMatrix();
  }
  if (n["offset_m"]) c.p_wire_sensor = get_vec(n["offset_m"], "frame.offset_m", 3);
}

void parse_calibration(const YAML::Node& n, CalibrationConfig& c, const std::string& base_dir) {
  check_keys(n, "calibration", {"type", "gain", "offset", "file"});
  const std::string t = n["type"] ? get_string(n["type"], "calibration.type") : std::string("none");
  if (t == "none") {
    c.source = CalibrationConfig::Source::kNone;
  } else if (t == "linear") {
    c.source = CalibrationConfig::Source::kLinear;
    if (n["gain"]) c.gain = get_mat(n["gain"], "calibration.gain", 6);
    if (n["offset"]) c.offset = get_vec(n["offset"], "calibration.offset", 6);
  } else if (t == "file") {
    c.source = CalibrationConfig::Source::kFile;
    if (!n["file"]) fail("calibration.file", "is required when calibration.type is 'file'");
    std::filesystem::path p = get_string(n["file"], "calibration.file");
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    c.file = p.string();
  } else {
    fail("calibration.type", "must be none, linear or file (got '" + t + "')");
  }
}

void parse_filter(const YAML::Node& n, LowPassConfig& c) {
  check_keys(n, "filter", {"type", "cutoff_hz", "rate_hz"});
  if (n["type"]) {
    const std::string t = get_string(n["type"], "filter.type");
    const auto ft = filter_type_from_string(t);
    if (!ft) fail("filter.type", "must be none, first_order or butterworth2 (got '" + t + "')");
    c.type = *ft;
  }
  if (n["cutoff_hz"]) c.cutoff_hz = get_double(n["cutoff_hz"], "filter.cutoff_hz");
  if (n["rate_hz"]) c.rate_hz = get_double(n["rate_hz"], "filter.rate_hz");
  if (c.type != FilterType::kNone) {
    if (!(c.rate_hz > 0.0)) fail("filter.rate_hz", "must be > 0");
    if (!(c.cutoff_hz > 0.0 && c.cutoff_hz < 0.49 * c.rate_hz))
      fail("filter.cutoff_hz", "must be in (0, 0.49·rate_hz) = (0, " + std::to_string(0.49 * c.rate_hz) +
                                   ") (got " + std::to_string(c.cutoff_hz) + ")");
  }
}

void parse_faults(const YAML::Node& n, FaultConfig& c) {
  check_keys(
      n, "faults",
      {"saturation", "spike_enabled", "spike_window", "spike_threshold", "spike_floor", "stale_timeout_s"});
  if (n["saturation"]) {
    if (n["saturation"].IsScalar())
      c.saturation.setConstant(get_double(n["saturation"], "faults.saturation"));
    else
      c.saturation = get_vec(n["saturation"], "faults.saturation", 6);
    if ((c.saturation.array() <= 0.0).any()) fail("faults.saturation", "must be > 0");
  }
  if (n["spike_enabled"]) c.spike_enabled = get_bool(n["spike_enabled"], "faults.spike_enabled");
  if (n["spike_window"]) c.spike_window = get_int(n["spike_window"], "faults.spike_window");
  if (n["spike_threshold"]) c.spike_threshold = get_double(n["spike_threshold"], "faults.spike_threshold");
  if (n["spike_floor"]) c.spike_floor = get_vec(n["spike_floor"], "faults.spike_floor", 6);
  if (n["stale_timeout_s"]) c.stale_timeout_s = get_double(n["stale_timeout_s"], "faults.stale_timeout_s");
  check(c.validate());
}

}  // namespace

std::optional<std::string> parse_pipeline_config(const YAML::Node& node, PipelineConfig& out,
                                                 const std::string& base_dir) {
  PipelineConfig c;
  try {
    if (node && !node.IsNull()) {
      check_keys(node, "", {"tare", "gravity", "frame", "calibration", "filter", "faults"});
      if (node["faults"]) parse_faults(node["faults"], c.faults);
      if (node["gravity"]) parse_gravity(node["gravity"], c.gravity);
      if (node["tare"]) parse_tare(node["tare"], c.tare);
      if (node["frame"]) parse_frame(node["frame"], c.frame);
      if (node["calibration"]) parse_calibration(node["calibration"], c.calibration, base_dir);
      if (node["filter"]) parse_filter(node["filter"], c.filter);
    }
    if (auto e = c.validate()) return "sensing config: " + *e;
  } catch (const KeyError& e) {
    return std::string(e.what());
  } catch (const YAML::Exception& e) {
    return std::string("sensing config: ") + e.what();
  }
  out = c;
  return std::nullopt;
}

std::optional<std::string> parse_pipeline_config_string(const std::string& yaml, PipelineConfig& out) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    return std::string("sensing config: YAML syntax error: ") + e.what();
  }
  return parse_pipeline_config(n, out, ".");
}

std::optional<std::string> load_pipeline_config_file(const std::string& path, PipelineConfig& out) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    return "sensing config: cannot read '" + path + "'";
  } catch (const YAML::Exception& e) {
    return "sensing config '" + path + "': YAML syntax error: " + e.what();
  }
  const auto dir = std::filesystem::path(path).parent_path();
  return parse_pipeline_config(n, out, dir.empty() ? "." : dir.string());
}

}  // namespace ftwire::sensing
