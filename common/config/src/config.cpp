#include "ftwire/config/config.hpp"

#include <cmath>
#include <filesystem>

namespace ftwire::config {

Config Config::load_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError("config error: " + path + ": file does not exist");
  try {
    YAML::Node n = YAML::LoadFile(path);
    if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError("config error: " + path + ": top level is not a mapping");
    return Config(n, path, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError("config error: " + path + ": malformed YAML at line " +
                      std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

Config Config::from_string(const std::string& text, const std::string& name) {
  try {
    YAML::Node n = YAML::Load(text);
    if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError("config error: " + name + ": top level is not a mapping");
    return Config(n, name, "");
  } catch (const YAML::Exception& e) {
    throw ConfigError("config error: " + name + ": malformed YAML at line " +
                      std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

bool Config::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

Config Config::section(const std::string& key) const {
  if (!has(key)) return Config(YAML::Node(YAML::NodeType::Map), file_, path(key));
  if (!node_[key].IsMap()) throw error(key, "expected a mapping");
  return Config(node_[key], file_, path(key));
}

double Config::number(const std::string& key, double fallback, double lo, double hi) const {
  const double v = get<double>(key, fallback);
  if (!std::isfinite(v)) throw error(key, "not a finite number");
  if (v < lo || v > hi) {
    throw error(key, "value " + std::to_string(v) + " outside [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "]");
  }
  return v;
}

std::vector<double> Config::numbers(const std::string& key, std::size_t n,
                                    const std::vector<double>& fallback) const {
  if (!has(key)) return fallback;
  if (!node_[key].IsSequence()) throw error(key, "expected a list of " + std::to_string(n) + " numbers");
  auto v = convert<std::vector<double>>(key);
  if (v.size() != n)
    throw error(key, "expected " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  for (double x : v) {
    if (!std::isfinite(x)) throw error(key, "not a finite number");
  }
  return v;
}

void Config::allow_only(const std::set<std::string>& allowed) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    const auto k = kv.first.as<std::string>();
    if (allowed.count(k) == 0) throw error(k, "unknown key");
  }
}

ConfigError Config::error(const std::string& key, const std::string& reason) const {
  return ConfigError("config error: " + file_ + ": key '" + path(key) + "': " + reason);
}

std::string Config::to_yaml() const {
  YAML::Emitter out;
  out << node_;
  return out.c_str();
}

std::string Config::scalar_text(const std::string& key) const {
  const auto n = node_[key];
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "<list>";
  if (n.IsMap()) return "<mapping>";
  return "";
}

}  // namespace ftwire::config
