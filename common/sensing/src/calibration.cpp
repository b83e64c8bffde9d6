#include "ftwire/sensing/calibration.hpp"

#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

namespace ftwire::sensing {
namespace {

using nlohmann::json;

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}
std::map<std::string, CalibrationLoader>& registry() {
  static std::map<std::string, CalibrationLoader> r;
  return r;
}

json vec_to_json(const Vec6& v) {
  json a = json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v(i));
  return a;
}

// Reads a 6-vector at `key`; sets error (naming the key) on failure.
bool json_to_vec(const json& j, const char* key, Vec6& out, std::string& error) {
  if (!j.contains(key)) {
    error = std::string("missing key '") + key + "'";
    return false;
  }
  const json& a = j.at(key);
  if (!a.is_array() || a.size() != 6) {
    error = std::string("key '") + key + "' must be an array of 6 numbers";
    return false;
  }
  for (std::size_t i = 0; i < 6; ++i) {
    if (!a[i].is_number()) {
      error = std::string("key '") + key + "[" + std::to_string(i) + "]' must be a number";
      return false;
    }
    out(static_cast<int>(i)) = a[i].get<double>();
  }
  if (!out.allFinite()) {
    error = std::string("key '") + key + "' must be finite";
    return false;
  }
  return true;
}

}  // namespace

std::optional<std::string> save_calibration(const LinearCalibration& cal, const std::string& path) {
  json j;
  j["format"] = "ftwire-calibration";
  j["version"] = 1;
  j["type"] = "linear";
  j["frame"] = "wire";
  j["units"] = "N·m, N (torque first)";
  json g = json::array();
  for (int r = 0; r < 6; ++r) g.push_back(vec_to_json(cal.gain().row(r).transpose()));
  j["gain"] = g;
  j["offset"] = vec_to_json(cal.offset());
  j["residual_rms"] = vec_to_json(cal.residual_rms);
  j["samples"] = cal.samples;
  std::ofstream f(path);
  if (!f) return "calibration: cannot write '" + path + "'";
  f << j.dump(2) << '\n';
  if (!f) return "calibration: write to '" + path + "' failed";
  return std::nullopt;
}

std::unique_ptr<Calibration> load_calibration(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = "calibration: cannot read '" + path + "'";
    return nullptr;
  }
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string text = ss.str();
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  const std::string where = "calibration '" + path + "': ";
  if (j.is_discarded() || !j.is_object()) {
    error = where + "not a JSON object";
    return nullptr;
  }
  if (j.value("format", "") != "ftwire-calibration") {
    error = where + "key 'format' must be \"ftwire-calibration\"";
    return nullptr;
  }
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1) {
    error = where + "key 'version' must be 1";
    return nullptr;
  }
  if (!j.contains("type") || !j["type"].is_string()) {
    error = where + "missing string key 'type'";
    return nullptr;
  }
  const std::string type = j["type"].get<std::string>();
  if (type != "linear") {
    CalibrationLoader loader;
    {
      std::lock_guard lock(registry_mutex());
      const auto it = registry().find(type);
      if (it != registry().end()) loader = it->second;
    }
    if (!loader) {
      error = where + "no loader registered for type '" + type + "' (is the learning module built?)";
      return nullptr;
    }
    std::string e;
    auto cal = loader(path, text, e);
    if (!cal) error = where + e;
    return cal;
  }
  std::string e;
  if (!j.contains("gain") || !j["gain"].is_array() || j["gain"].size() != 6) {
    error = where + "key 'gain' must be 6 rows of 6 numbers";
    return nullptr;
  }
  Mat6 G;
  for (std::size_t r = 0; r < 6; ++r) {
    Vec6 row;
    json holder;
    holder["row"] = j["gain"][r];
    if (!json_to_vec(holder, "row", row, e)) {
      error = where + "key 'gain[" + std::to_string(r) + "]' must be an array of 6 finite numbers";
      return nullptr;
    }
    G.row(static_cast<int>(r)) = row.transpose();
  }
  Vec6 o;
  if (!json_to_vec(j, "offset", o, e)) {
    error = where + e;
    return nullptr;
  }
  auto cal = std::make_unique<LinearCalibration>(G, o);
  if (j.contains("residual_rms")) {
    if (!json_to_vec(j, "residual_rms", cal->residual_rms, e)) {
      error = where + e;
      return nullptr;
    }
  }
  if (j.contains("samples") && j["samples"].is_number_unsigned())
    cal->samples = j["samples"].get<std::size_t>();
  return cal;
}

void register_calibration_loader(const std::string& type, CalibrationLoader loader) {
  if (type == "linear") return;
  std::lock_guard lock(registry_mutex());
  registry()[type] = std::move(loader);
}

}  // namespace ftwire::sensing
