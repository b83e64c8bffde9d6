#pragma once
/// @file YAML configuration with errors that name the file and the key. Every service reads its
/// settings through this class, so a bad or missing key stops it with one clear line.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftwire::config {

/// "config error: <file>: key '<path>': <reason>".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Config {
 public:
  /// An empty configuration (every get() returns its default, every required() throws).
  Config() : node_(YAML::Node(YAML::NodeType::Map)), file_("<defaults>") {}
  /// Loads a YAML file; throws ConfigError if it is missing or malformed.
  static Config load_file(const std::string& path);
  /// Parses YAML text; `name` stands for the file in messages.
  static Config from_string(const std::string& text, const std::string& name = "<string>");

  bool has(const std::string& key) const;
  /// Sub-section `key` (an empty section if absent); throws if present but not a map.
  Config section(const std::string& key) const;

  template <class T>
  T required(const std::string& key) const {
    if (!has(key)) throw error(key, "missing");
    return convert<T>(key);
  }
  template <class T>
  T get(const std::string& key, const T& fallback) const {
    return has(key) ? convert<T>(key) : fallback;
  }
  /// A finite number in [lo, hi].
  double number(const std::string& key, double fallback, double lo, double hi) const;
  /// A list of exactly `n` finite numbers.
  std::vector<double> numbers(const std::string& key, std::size_t n,
                              const std::vector<double>& fallback) const;

  /// Throws on any key of this section not in `allowed` (catches typos).
  void allow_only(const std::set<std::string>& allowed) const;

  ConfigError error(const std::string& key, const std::string& reason) const;
  /// This section as YAML text (for libraries with their own YAML loaders).
  std::string to_yaml() const;
  const std::string& file() const { return file_; }
  std::string path(const std::string& key) const { return prefix_.empty() ? key : prefix_ + "." + key; }

 private:
  Config(const YAML::Node& node, std::string file, std::string prefix)
      : node_(node), file_(std::move(file)), prefix_(std::move(prefix)) {}
  template <class T>
  T convert(const std::string& key) const {
    try {
      return node_[key].as<T>();
    } catch (const YAML::Exception&) {
      throw error(key, "cannot read value '" + scalar_text(key) + "' as the expected type");
    }
  }
  std::string scalar_text(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
};

}  // namespace ftwire::config
