#include "ftwire/config/config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "ftwire/text/one_line.hpp"

namespace ftwire::config {
namespace {

using text::one_line;

ConfigError file_error(const std::string& file, const std::string& what) {
  return ConfigError(one_line("config error: " + file + ": " + what));
}

/// Why `text` is not a YAML character stream in UTF-8, with its line; nothing when it is. YAML
/// allows only printable characters (YAML 1.2 §5.1: tab, LF, CR, U+0020–U+007E, U+0085,
/// U+00A0–U+D7FF, U+E000–U+FFFD, U+10000–U+10FFFF). yaml-cpp passes other bytes through, and
/// what it then emits need not load again: bytes FE FF at the start of a to_yaml() section
/// (a key written so in the file) read back as a UTF-16 byte-order mark.
std::optional<std::string> text_problem(const std::string& text) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < text.size();) {
    const auto b0 = static_cast<unsigned char>(text[i]);
    std::size_t n = 1;
    char32_t cp = b0;
    if (b0 >= 0x80) {
      n = b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 0;
      cp = b0 & (0x7Fu >> n);
      bool ok = n >= 2 && b0 < 0xF5 && i + n <= text.size();
      for (std::size_t k = 1; ok && k < n; ++k) {
        const auto b = static_cast<unsigned char>(text[i + k]);
        ok = (b & 0xC0u) == 0x80u;
        cp = (cp << 6) | (b & 0x3Fu);
      }
      constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
      if (!ok || cp < kMin[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02X", b0);
        return "line " + std::to_string(line) + ": not UTF-8 text (byte " + hex + ")";
      }
    }
    const bool printable = cp == 0x9 || cp == 0xA || cp == 0xD || (cp >= 0x20 && cp <= 0x7E) || cp == 0x85 ||
                           (cp >= 0xA0 && cp <= 0xD7FF) || (cp >= 0xE000 && cp <= 0xFFFD) || cp >= 0x10000;
    if (!printable) {
      char u[16];
      std::snprintf(u, sizeof u, "U+%04X", static_cast<unsigned>(cp));
      return "line " + std::to_string(line) + ": character " + u + " is not allowed in YAML";
    }
    if (cp == '\n') ++line;
    i += n;
  }
  return std::nullopt;
}

/// Refuses a list or mapping used as a key anywhere in the tree (`[a, b]: 1`, `? {a: 1}`):
/// settings are named by plain keys, and yaml-cpp does not write such keys back correctly.
/// Iterative, each collection visited once (an alias can make the tree a cyclic graph).
void check_keys(const YAML::Node& root, const std::string& file) {
  std::vector<YAML::Node> todo{root};
  std::set<std::size_t> seen;  // source positions of the collections already checked
  while (!todo.empty()) {
    const YAML::Node n = todo.back();
    todo.pop_back();
    if (!n.IsMap() && !n.IsSequence()) continue;
    if (!seen.insert(static_cast<std::size_t>(n.Mark().pos)).second) continue;
    for (const auto& kv : n) {
      if (n.IsSequence()) {
        todo.push_back(kv);
        continue;
      }
      if (kv.first.IsMap() || kv.first.IsSequence())
        throw file_error(file, "line " + std::to_string(kv.first.Mark().line + 1) +
                                   ": a key must be a plain name, not a list or mapping");
      todo.push_back(kv.second);
    }
  }
}

}  // namespace

Config Config::load_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw file_error(path, "file does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) throw file_error(path, "not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw file_error(path, "cannot be read");
  return from_string(text.str(), path);
}

Config Config::from_string(const std::string& text, const std::string& name) {
  if (auto bad = text_problem(text)) throw file_error(name, *bad);
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw file_error(name, "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
  if (!n.IsMap()) throw file_error(name, "top level is not a mapping");
  check_keys(n, name);
  return Config(n, name, "");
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
    // A list or mapping as a key (`[a, b]: 1`, `? {a: 1}`) is never a setting's name.
    if (!kv.first.IsScalar()) throw error("?", "unknown key (a list or mapping, not a name)");
    const std::string& k = kv.first.Scalar();
    if (allowed.count(k) == 0) throw error(k, "unknown key");
  }
}

ConfigError Config::error(const std::string& key, const std::string& reason) const {
  return file_error(file_, "key '" + path(key) + "': " + reason);
}

namespace {

/// ASCII only: characters beyond it (and control characters) as escapes in double quotes; emitted
/// raw, some did not load again to the same value (U+007F, U+FFFE, ...).
std::string emit(const YAML::Node& node, bool quote_all) {
  YAML::Emitter out;
  out.SetOutputCharset(YAML::EscapeNonAscii);
  if (quote_all) out.SetStringFormat(YAML::DoubleQuoted);
  out << node;
  return out.c_str();
}

}  // namespace

std::string Config::to_yaml() const {
  // yaml-cpp writes some strings plain that do not read back as written (a key "--- x" reads as
  // a document marker): check, and quote every string then (numbers and booleans still convert).
  std::string plain = emit(node_, false);
  try {
    if (emit(YAML::Load(plain), false) == plain) return plain;
  } catch (const YAML::Exception&) {  // does not load at all: the quoted form below
  }
  return emit(node_, true);
}

std::string Config::scalar_text(const std::string& key) const {
  constexpr std::size_t kMaxQuoted = 80;  // a long value is cut in the message
  const auto n = node_[key];
  if (n.IsScalar()) {
    const std::string& v = n.Scalar();
    return v.size() <= kMaxQuoted ? v : v.substr(0, kMaxQuoted) + "...";
  }
  if (n.IsSequence()) return "<list>";
  if (n.IsMap()) return "<mapping>";
  return "";
}

}  // namespace ftwire::config
