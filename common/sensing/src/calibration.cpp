#include "ftwire/sensing/calibration.hpp"

#include <cmath>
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

Monomials quadratic_monomials(const Vec6& w) {
  Monomials m;
  int k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = i; j < 6; ++j) m(k++) = w(i) * w(j);
  }
  return m;
}

namespace {

json matrix_to_json(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

// Reads `key` as 6 rows of `cols` finite numbers into out (6 × cols); error names the key and row.
bool json_to_rows(const json& j, const char* key, Eigen::Index cols, Eigen::MatrixXd& out,
                  std::string& error) {
  const std::string n = std::to_string(cols);
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 6) {
    error = std::string("key '") + key + "' must be 6 rows of " + n + " numbers";
    return false;
  }
  out.resize(6, cols);
  for (std::size_t r = 0; r < 6; ++r) {
    const json& row = j[key][r];
    bool good = row.is_array() && row.size() == static_cast<std::size_t>(cols);
    for (std::size_t c = 0; good && c < row.size(); ++c) {
      good = row[c].is_number() && std::isfinite(row[c].get<double>());
      if (good) out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c].get<double>();
    }
    if (!good) {
      error = std::string("key '") + key + "[" + std::to_string(r) + "]' must be an array of " + n +
              " finite numbers";
      return false;
    }
  }
  return true;
}

std::optional<std::string> write_calibration(const char* type, const Mat6& gain, const Vec6& offset,
                                             const Vec6& residual_rms, std::size_t samples, const json& extra,
                                             const std::string& path) {
  json j;
  j["format"] = "ftwire-calibration";
  j["version"] = 1;
  j["type"] = type;
  j["frame"] = "wire";
  j["units"] = "N·m, N (torque first)";
  j["gain"] = matrix_to_json(gain);
  j["offset"] = vec_to_json(offset);
  for (const auto& [k, v] : extra.items()) j[k] = v;
  j["residual_rms"] = vec_to_json(residual_rms);
  j["samples"] = samples;
  std::ofstream f(path);
  if (!f) return "calibration: cannot write '" + path + "'";
  f << j.dump(2) << '\n';
  if (!f) return "calibration: write to '" + path + "' failed";
  return std::nullopt;
}

}  // namespace

std::optional<std::string> save_calibration(const LinearCalibration& cal, const std::string& path) {
  return write_calibration("linear", cal.gain(), cal.offset(), cal.residual_rms, cal.samples, json::object(),
                           path);
}

std::optional<std::string> save_calibration(const QuadraticCalibration& cal, const std::string& path) {
  json extra;
  extra["quadratic"] = matrix_to_json(cal.quadratic());
  extra["monomials"] = "w_i*w_j for i <= j: (0,0), (0,1), ..., (0,5), (1,1), ..., (5,5)";
  return write_calibration("quadratic", cal.gain(), cal.offset(), cal.residual_rms, cal.samples, extra, path);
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
  if (type != "linear" && type != "quadratic") {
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
  Eigen::MatrixXd G;
  Eigen::MatrixXd Q;
  Vec6 o;
  Vec6 rms = Vec6::Zero();
  if (!json_to_rows(j, "gain", 6, G, e) || (type == "quadratic" && !json_to_rows(j, "quadratic", 21, Q, e)) ||
      !json_to_vec(j, "offset", o, e) ||
      (j.contains("residual_rms") && !json_to_vec(j, "residual_rms", rms, e))) {
    error = where + e;
    return nullptr;
  }
  const std::size_t samples =
      j.contains("samples") && j["samples"].is_number_unsigned() ? j["samples"].get<std::size_t>() : 0;
  if (type == "quadratic") {
    auto cal = std::make_unique<QuadraticCalibration>(Mat6(G), QuadraticCalibration::Quadratic(Q), o);
    cal->residual_rms = rms;
    cal->samples = samples;
    return cal;
  }
  auto cal = std::make_unique<LinearCalibration>(Mat6(G), o);
  cal->residual_rms = rms;
  cal->samples = samples;
  return cal;
}

void register_calibration_loader(const std::string& type, CalibrationLoader loader) {
  if (type == "linear" || type == "quadratic") return;
  std::lock_guard lock(registry_mutex());
  registry()[type] = std::move(loader);
}

}  // namespace ftwire::sensing
