// Fuzz harness: the YAML configuration loader (common/config) as the services use it.
//
// Input: the text of a configuration file. The harness loads it with Config::from_string (the
// parser load_file uses), then reads it the way run_service and the services do: the top-level
// key check, the `dds:` section (participant_config in common/service), and for every section
// and key that the text holds (plus the usual names) every typed reader, required(), number(),
// numbers(), allow_only() and to_yaml() followed by re-loading that text.
// Invariant (README: "a bad or missing key stops the service with one line naming the key and
// the file"): every failure is a config::ConfigError whose message is one line starting with
// "config error: <file>"; any other exception, a crash, or a to_yaml() that does not load again
// is a bug.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "ftwire/config/config.hpp"
#include "fuzz_check.hpp"

namespace {

using ftwire::config::Config;
using ftwire::config::ConfigError;

const std::string kFile = "fuzz.yaml";
/// Keys read per input, at most (aliases can make a small text a deep or cyclic tree).
constexpr int kKeyBudget = 48;
int budget = 0;

void check_message(const ConfigError& e) {
  const std::string m = e.what();
  FTWIRE_FUZZ_CHECK(m.rfind("config error: " + kFile, 0) == 0, "message does not name the file: " + m);
  FTWIRE_FUZZ_CHECK(m.find('\n') == std::string::npos && m.find('\r') == std::string::npos,
                    "message is not one line: " + m);
}

/// Runs one reader: ConfigError is an expected answer; anything else is a bug.
void expect(const char* what, const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    check_message(e);
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string(what) + ": threw a non-ConfigError: " + e.what());
  }
}

/// Scalar keys of the mapping at `node` (a separate parse, only to know which names to ask for).
std::vector<std::string> keys_of(const YAML::Node& node) {
  std::vector<std::string> keys;
  if (!node.IsMap()) return keys;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) keys.push_back(kv.first.Scalar());
    if (keys.size() >= 16) break;
  }
  return keys;
}

void exercise(const Config& c, const YAML::Node& node, int depth);

/// `s` with what yaml-cpp's emitter cannot write replaced by U+FFFD, as it does: bytes that are not
/// UTF-8 (escapes such as "\ud800" produce them), surrogates, and the noncharacters U+FFFE, U+FFFF.
std::string as_emitted(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b0 = static_cast<unsigned char>(s[i]);
    std::size_t n = b0 < 0x80 ? 1 : b0 >= 0xF0 ? 4 : b0 >= 0xE0 ? 3 : b0 >= 0xC0 ? 2 : 0;
    char32_t cp = n == 1 ? b0 : b0 & (0x7Fu >> n);
    bool ok = n >= 1 && b0 < 0xF5 && i + n <= s.size();
    for (std::size_t k = 1; ok && k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      ok = (b & 0xC0u) == 0x80u;
      cp = (cp << 6) | (b & 0x3Fu);
    }
    constexpr char32_t kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    ok = ok && cp >= kMin[n] && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF) && cp != 0xFFFE &&
         cp != 0xFFFF;
    if (ok) {
      out.append(s, i, n);
      i += n;
    } else {
      out += "\xEF\xBF\xBD";
      i += std::max<std::size_t>(n == 0 || i + n > s.size() ? 1 : n, 1);
    }
  }
  return out;
}

/// Same node types, scalar texts (as emitted), sequence elements and map entries (in order); tags
/// and styles are not compared. Below depth 32 or after 20000 nodes (aliases can make the tree a
/// cyclic graph) the trees count as equal.
int nodes_left = 0;
bool same_tree(const YAML::Node& a, const YAML::Node& b, int depth) {
  if (depth > 32 || --nodes_left < 0) return true;
  if (a.Type() != b.Type()) return false;
  if (a.IsScalar()) return as_emitted(a.Scalar()) == b.Scalar();
  if (!a.IsSequence() && !a.IsMap()) return true;
  if (a.size() != b.size()) return false;
  auto i = a.begin();
  auto j = b.begin();
  for (; i != a.end() && j != b.end(); ++i, ++j) {
    if (a.IsSequence()
            ? !same_tree(*i, *j, depth + 1)
            : !same_tree(i->first, j->first, depth + 1) || !same_tree(i->second, j->second, depth + 1))
      return false;
  }
  return true;
}

void read_key(const Config& c, const YAML::Node& node, const std::string& k, int depth) {
  if (--budget < 0) return;
  expect("has", [&] { (void)c.has(k); });
  expect("get<string>", [&] { (void)c.get<std::string>(k, ""); });
  expect("get<double>", [&] { (void)c.get<double>(k, 0.0); });
  expect("get<int>", [&] { (void)c.get<int>(k, 0); });
  expect("get<uint32>", [&] { (void)c.get<std::uint32_t>(k, 0U); });
  expect("get<bool>", [&] { (void)c.get<bool>(k, false); });
  expect("get<vector<double>>", [&] { (void)c.get<std::vector<double>>(k, {}); });
  expect("get<vector<string>>", [&] { (void)c.get<std::vector<std::string>>(k, {}); });
  expect("required<string>", [&] { (void)c.required<std::string>(k); });
  expect("number", [&] { (void)c.number(k, 0.0, -1e9, 1e9); });
  expect("numbers(3)", [&] { (void)c.numbers(k, 3, {0, 0, 0}); });
  expect("numbers(6)", [&] { (void)c.numbers(k, 6, {0, 0, 0, 0, 0, 0}); });
  if (depth < 6) {
    expect("section", [&] {
      const Config s = c.section(k);
      YAML::Node child;
      try {
        const YAML::Node& map = node;  // const operator[]: never inserts
        if (map.IsMap()) child = map[k];
      } catch (const YAML::Exception&) {
        child = YAML::Node();
      }
      exercise(s, child, depth + 1);
    });
  }
}

void exercise(const Config& c, const YAML::Node& node, int depth) {
  std::set<std::string> keys;
  for (const auto& k : keys_of(node)) keys.insert(k);
  expect("allow_only(keys)", [&] { c.allow_only(keys); });
  expect("allow_only({})", [&] { c.allow_only({}); });
  if (depth == 0)
    for (const char* k : {"dds", "domain_id", "world", "enabled", ""}) keys.insert(k);
  for (const auto& k : keys) read_key(c, node, k, depth);
  expect("error", [&] { check_message(c.error("k", "reason")); });
  expect("to_yaml", [&] {
    // Libraries load a section's text with their own YAML::Load (sim_service → parse_world_config):
    // it must load again, to the same tree, and Config must accept it too.
    const std::string text = c.to_yaml();
    try {
      const YAML::Node again = YAML::Load(text);
      nodes_left = 20000;
      if (node.IsDefined() && node.IsMap())
        FTWIRE_FUZZ_CHECK(same_tree(node, again, 0), "to_yaml() does not load to the same values:\n" + text);
    } catch (const YAML::Exception& e) {
      FTWIRE_FUZZ_CHECK(false,
                        std::string("to_yaml() does not load again (YAML::Load): ") + e.what() + "\n" + text);
    }
    try {
      (void)Config::from_string(text, kFile);
    } catch (const ConfigError& e) {
      // A section always emits as a mapping, so it must load again.
      FTWIRE_FUZZ_CHECK(false, std::string("to_yaml() does not load again: ") + e.what() + "\n" + text);
    }
  });
}

/// The reads of run_service / participant_config (common/service/src/service.cpp).
void as_service(const Config& root) {
  expect("top-level keys", [&] {
    root.allow_only({"dds", "ftwire-sim", "ftwire-sensing", "ftwire-shape", "ftwire-identify", "ftwire-plan",
                     "ftwire-arm", "ftwire-probe"});
  });
  expect("dds", [&] {
    const Config s = root.section("dds");
    s.allow_only({"domain_id", "profiles_file", "discovery_server", "security"});
    (void)s.number("domain_id", 0, 0, 232);
    (void)s.get<std::string>("profiles_file", "");
    (void)s.get<std::string>("discovery_server", "");
    const Config sec = s.section("security");
    sec.allow_only({"enabled", "identity_ca", "identity_certificate", "private_key", "permissions_ca",
                    "governance", "permissions"});
    if (sec.get<bool>("enabled", false)) (void)sec.required<std::string>("identity_ca");
  });
  expect("service section", [&] {
    const Config s = root.section("ftwire-sim");
    (void)s.get<std::string>("mode", "realtime");
    (void)s.number("speed", 1.0, 0.01, 100.0);
    (void)s.section("world").to_yaml();
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node raw;
  try {
    raw = YAML::Load(text);
  } catch (const std::exception&) {
    raw = YAML::Node();
  }
  budget = kKeyBudget;
  try {
    const Config root = Config::from_string(text, kFile);
    as_service(root);
    exercise(root, raw, 0);
  } catch (const ConfigError& e) {
    check_message(e);
  } catch (const std::exception& e) {
    FTWIRE_FUZZ_CHECK(false, std::string("from_string threw a non-ConfigError: ") + e.what());
  }
  return 0;
}
