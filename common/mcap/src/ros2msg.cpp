#include "ftwire/mcap/ros2msg.hpp"

#include <cctype>
#include <deque>
#include <set>
#include <stdexcept>

#include "ftwire/text/one_line.hpp"

namespace ftwire::mcap {
namespace {

struct Token {
  std::string text;
  int line;
};

struct ParseError : std::runtime_error {
  ParseError(int line, const std::string& what)
      : std::runtime_error("line " + std::to_string(line) + ": " + what) {}
};

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  int line = 1;
  std::size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (c == '#') {  // preprocessor lines (#pragma once, #include): the includes are resolved by name
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (s.substr(i, 2) == "//") {
      while (i < s.size() && s[i] != '\n') ++i;
    } else if (s.substr(i, 2) == "/*") {
      const auto end = s.find("*/", i + 2);
      if (end == std::string_view::npos) throw ParseError(line, "unterminated comment");
      for (std::size_t k = i; k < end; ++k) line += s[k] == '\n' ? 1 : 0;
      i = end + 2;
    } else if (std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.') {
      std::size_t j = i;
      while (j < s.size() &&
             (std::isalnum(static_cast<unsigned char>(s[j])) != 0 || s[j] == '_' || s[j] == '.' ||
              (j == i && s[j] == '-') || (s[j] == ':' && j + 1 < s.size() && s[j + 1] == ':') ||
              (s[j] == ':' && j > i && s[j - 1] == ':')))
        ++j;
      out.push_back({std::string(s.substr(i, j - i)), line});
      i = j;
    } else if (std::string_view("{}<>;,[]=").find(c) != std::string_view::npos) {
      out.push_back({std::string(1, c), line});
      ++i;
    } else {
      throw ParseError(line, "unexpected character '" + text::one_line(std::string(1, c)) + "'");
    }
  }
  return out;
}

class IdlParser {
 public:
  explicit IdlParser(std::vector<Token> t) : t_(std::move(t)) {}

  std::vector<MsgDefinition> run() {
    while (!at_end()) top();
    if (!modules_.empty()) throw ParseError(last_line(), "module " + modules_.back() + " is not closed");
    std::vector<MsgDefinition> out;
    for (auto& s : structs_) {
      if (auto it = constants_.find(s.name); it != constants_.end()) s.text = it->second + s.text;
      out.push_back(std::move(s));
    }
    for (const auto& [name, text] : constants_) {
      bool used = false;
      for (const auto& s : out) used = used || s.name == name;
      if (!used) throw ParseError(last_line(), "constants module for " + name + " without its struct");
    }
    return out;
  }

 private:
  void top() {
    const Token& k = next();
    if (k.text == "module") {
      const Token& name = next();
      expect("{");
      modules_.push_back(name.text);
    } else if (k.text == "}") {
      expect(";");
      if (modules_.empty()) throw ParseError(k.line, "'}' without an open module");
      modules_.pop_back();
    } else if (k.text == "struct") {
      structure(k.line);
    } else if (k.text == "const") {
      constant(k.line);
    } else {
      throw ParseError(k.line, "expected module, struct or const, got '" + text::one_line(k.text) + "'");
    }
  }

  // "pkg/msg" from the open modules (pkg::msg, optionally a <Name>_Constants inside).
  std::string package(int line) const {
    if (modules_.size() < 2 || modules_[1] != "msg")
      throw ParseError(line, "types must be inside 'module <pkg> { module msg {'");
    return modules_[0];
  }

  void structure(int line) {
    const std::string pkg = package(line);
    if (modules_.size() != 2) throw ParseError(line, "struct inside module " + modules_.back());
    MsgDefinition d;
    d.name = pkg + "/msg/" + next().text;
    expect("{");
    std::string fields;
    while (peek().text != "}") {
      const int fline = peek().line;
      std::string type = type_spec(pkg, &d.dependencies);
      const std::string name = next().text;
      if (peek().text == "[") {
        next();
        const std::string n = next().text;
        expect("]");
        type += "[" + n + "]";
      }
      expect(";");
      if (name.empty() || std::isalpha(static_cast<unsigned char>(name[0])) == 0)
        throw ParseError(fline, "bad field name '" + text::one_line(name) + "'");
      fields += type + " " + name + "\n";
    }
    next();
    expect(";");
    d.text = std::move(fields);
    structs_.push_back(std::move(d));
  }

  void constant(int line) {
    package(line);
    if (modules_.size() != 3 || modules_[2].size() <= 10 ||
        modules_[2].substr(modules_[2].size() - 10) != "_Constants")
      throw ParseError(line, "const outside a '<Name>_Constants' module");
    const std::string type = type_spec(modules_[0], nullptr);
    const std::string name = next().text;
    expect("=");
    const std::string value = next().text;
    expect(";");
    const std::string owner = modules_[0] + "/msg/" + modules_[2].substr(0, modules_[2].size() - 10);
    constants_[owner] += type + " " + name + "=" + value + "\n";
  }

  // An IDL type → its .msg spelling; nested message types are added to `deps`.
  std::string type_spec(const std::string& pkg, std::vector<std::string>* deps) {
    const Token& k = next();
    const std::string& w = k.text;
    if (w == "unsigned") {
      const std::string w2 = next().text;
      if (w2 == "short") return "uint16";
      if (w2 == "long") {
        if (peek().text == "long") {
          next();
          return "uint64";
        }
        return "uint32";
      }
      throw ParseError(k.line, "unknown type 'unsigned " + text::one_line(w2) + "'");
    }
    if (w == "long") {
      if (peek().text == "long") {
        next();
        return "int64";
      }
      if (peek().text == "double") throw ParseError(k.line, "long double has no ROS 2 type");
      return "int32";
    }
    static const std::map<std::string, std::string, std::less<>> kPrimitive = {
        {"boolean", "bool"},  {"octet", "uint8"},   {"char", "char"},      {"wchar", "wchar"},
        {"short", "int16"},   {"float", "float32"}, {"double", "float64"}, {"int8", "int8"},
        {"uint8", "uint8"},   {"int16", "int16"},   {"uint16", "uint16"},  {"int32", "int32"},
        {"uint32", "uint32"}, {"int64", "int64"},   {"uint64", "uint64"}};
    if (auto it = kPrimitive.find(w); it != kPrimitive.end()) return it->second;
    if (w == "string" || w == "wstring") {
      if (peek().text == "<") {
        next();
        const std::string n = next().text;
        expect(">");
        return w + "<=" + n;
      }
      return w;
    }
    if (w == "sequence") {
      expect("<");
      const std::string inner = type_spec(pkg, deps);
      std::string bound;
      if (peek().text == ",") {
        next();
        bound = "<=" + next().text;
      }
      expect(">");
      return inner + "[" + bound + "]";
    }
    // A message type: pkg::msg::Name, or Name in this package.
    std::string dep_pkg = pkg, name = w;
    if (const auto p = w.find("::"); p != std::string::npos) {
      const auto q = w.find("::", p + 2);
      if (q == std::string::npos || w.substr(p + 2, q - p - 2) != "msg" ||
          w.find("::", q + 2) != std::string::npos)
        throw ParseError(k.line, "type '" + text::one_line(w) + "' is not <pkg>::msg::<Name>");
      dep_pkg = w.substr(0, p);
      name = w.substr(q + 2);
    }
    if (name.empty() || std::isupper(static_cast<unsigned char>(name[0])) == 0)
      throw ParseError(k.line, "unknown type '" + text::one_line(w) + "'");
    if (deps == nullptr) throw ParseError(k.line, "a constant of message type '" + text::one_line(w) + "'");
    deps->push_back(dep_pkg + "/msg/" + name);
    return dep_pkg + "/" + name;
  }

  const Token& next() {
    if (at_end()) throw ParseError(last_line(), "unexpected end of file");
    return t_[i_++];
  }
  const Token& peek() {
    if (at_end()) throw ParseError(last_line(), "unexpected end of file");
    return t_[i_];
  }
  void expect(const char* s) {
    const Token& k = next();
    if (k.text != s)
      throw ParseError(k.line, std::string("expected '") + s + "', got '" + text::one_line(k.text) + "'");
  }
  [[nodiscard]] bool at_end() const { return i_ >= t_.size(); }
  [[nodiscard]] int last_line() const { return t_.empty() ? 1 : t_.back().line; }

  std::vector<Token> t_;
  std::size_t i_ = 0;
  std::vector<std::string> modules_;
  std::vector<MsgDefinition> structs_;
  std::map<std::string, std::string> constants_;
};

}  // namespace

std::vector<MsgDefinition> parse_idl(std::string_view idl, std::string& error) {
  error.clear();
  try {
    return IdlParser(tokenize(idl)).run();
  } catch (const ParseError& e) {
    error = e.what();
    return {};
  }
}

std::optional<std::string> MsgLibrary::add_idl(std::string_view idl, std::string_view file) {
  std::string error;
  auto defs = parse_idl(idl, error);
  if (!error.empty()) return text::one_line(file) + ": " + error;
  for (auto& d : defs) {
    const std::string name = d.name;
    if (!types_.emplace(name, std::move(d)).second)
      return text::one_line(file) + ": type " + name + " defined twice";
  }
  return std::nullopt;
}

std::optional<std::string> MsgLibrary::schema(std::string_view type) const {
  const auto root = types_.find(type);
  if (root == types_.end()) return std::nullopt;
  std::string out = root->second.text;
  std::set<std::string, std::less<>> seen{std::string(type)};
  std::deque<std::string> queue(root->second.dependencies.begin(), root->second.dependencies.end());
  while (!queue.empty()) {
    const std::string t = queue.front();
    queue.pop_front();
    if (!seen.insert(t).second) continue;
    const auto it = types_.find(t);
    if (it == types_.end()) return std::nullopt;
    // "pkg/msg/Name" → "MSG: pkg/Name", as ROS 2 tools write the delimiter.
    const auto slash = t.find('/');
    out += std::string(80, '=') + "\nMSG: " + t.substr(0, slash) + "/" + t.substr(t.rfind('/') + 1) + "\n";
    out += it->second.text;
    queue.insert(queue.end(), it->second.dependencies.begin(), it->second.dependencies.end());
  }
  return out;
}

}  // namespace ftwire::mcap
