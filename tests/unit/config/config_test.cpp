/// Unit tests of common/config: every error names the file and the key.
#include "ftwire/config/config.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "ftwire/test/child_process.hpp"

namespace ftwire::config {
namespace {

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ReadsTypedValuesSectionsAndDefaults) {
  const auto c = Config::from_string("a: 1.5\nname: x\nsub:\n  n: 3\n  v: [1, 2, 3]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(c.required<double>("a"), 1.5);
  EXPECT_EQ(c.get<std::string>("name", "y"), "x");
  EXPECT_EQ(c.get<int>("missing", 4), 4);
  EXPECT_EQ(c.section("sub").required<int>("n"), 3);
  EXPECT_EQ(c.section("sub").numbers("v", 3, {}), (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.section("absent").get<int>("n", 9), 9);
}

TEST(Config, ErrorsNameTheFileAndTheFullKey) {
  const auto c = Config::from_string("sub:\n  n: abc\n  v: [1, 2]\n  r: 7\n  typo: 1\n", "svc.yaml");
  const auto s = c.section("sub");
  EXPECT_EQ(what_of([&] { s.required<int>("n"); }),
            "config error: svc.yaml: key 'sub.n': cannot read value 'abc' as the expected type");
  EXPECT_EQ(what_of([&] { s.required<int>("gone"); }), "config error: svc.yaml: key 'sub.gone': missing");
  EXPECT_NE(what_of([&] { s.numbers("v", 3, {}); }).find("key 'sub.v': expected 3 numbers, got 2"),
            std::string::npos);
  EXPECT_NE(what_of([&] { s.number("r", 0, 0, 5); }).find("key 'sub.r': value 7"), std::string::npos);
  EXPECT_NE(what_of([&] {
              s.allow_only({"n", "v", "r"});
            }).find("key 'sub.typo': unknown key"),
            std::string::npos);
  EXPECT_NE(what_of([&] { c.section("sub").section("n"); }).find("expected a mapping"), std::string::npos);
}

TEST(Config, MalformedAndMissingFiles) {
  EXPECT_NE(what_of([] {
              Config::load_file("/nonexistent/x.yaml");
            }).find("/nonexistent/x.yaml: file does not exist"),
            std::string::npos);
  const std::string path = test::temp_dir("config") + "/bad.yaml";
  std::ofstream(path) << "a: [1, 2\nb: 3\n";
  const auto msg = what_of([&] { Config::load_file(path); });
  EXPECT_NE(msg.find(path), std::string::npos);
  EXPECT_NE(msg.find("malformed YAML at line"), std::string::npos);
  EXPECT_NE(what_of([] { Config::from_string("- 1\n- 2\n", "list.yaml"); }).find("not a mapping"),
            std::string::npos);
  EXPECT_NE(what_of([] { Config::from_string("x: .nan\n", "n.yaml").number("x", 0, -1, 1); }).find("finite"),
            std::string::npos);
}

}  // namespace
}  // namespace ftwire::config
