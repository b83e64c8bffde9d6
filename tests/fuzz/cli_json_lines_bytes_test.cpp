// Regression (issue 17, fuzzing): a line holding bytes that are not UTF-8 used to end
// `ftwire model …` and `ftwire sim equilibrium` (exit 1, "invalid UTF-8 byte": the parse error
// quoted the bytes and writing the answer threw), leaving every later line unanswered. Through
// the built executable: each bad line gets an {"error"} object, the good line after it a
// result, and the exit code is 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftwire/test/child_process.hpp"

namespace {

using nlohmann::json;

struct Run {
  int exit_code = -1;
  std::vector<std::string> raw;  ///< stdout lines as written
  std::vector<json> lines;       ///< the same, parsed (strict UTF-8); discarded if one does not parse
  std::string parse_error;
};

Run run_cli(const std::string& args, const std::vector<std::string>& input) {
  const std::filesystem::path dir = ftwire::test::temp_dir("cli-bytes");
  const auto in_path = dir / "in.jsonl";
  const auto out_path = dir / "out.jsonl";
  {
    std::ofstream f(in_path, std::ios::binary);
    for (const auto& l : input) f << l << '\n';
  }
  const std::string cmd = ftwire::test::binary("ftwire") + " " + args + " < " + in_path.string() + " > " +
                          out_path.string() + " 2>/dev/null";
  const int status = std::system(cmd.c_str());  // NOLINT(cert-env33-c): test runs a built binary
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(out_path, std::ios::binary);
  std::string line;
  while (std::getline(f, line)) {
    r.raw.push_back(line);
    try {
      r.lines.push_back(json::parse(line));
    } catch (const json::exception& e) {
      r.parse_error = e.what();
    }
  }
  std::filesystem::remove_all(dir);
  return r;
}

/// Lines that are not UTF-8 (or not JSON because of a stray byte), each on its own line.
const std::vector<std::string> kBadLines = {
    "\xff",                                                                 // lone byte, not JSON at all
    "{\"c\": [0.042, 0.055, 0.055], \"L\": 0.82, \"note\": \"\xc3\x28\"}",  // bad continuation in a string
    "{\"c\": [0.042, 0.055, 0.055], \"L\": 0.82, \"a\": [1, 2\xfe]}",       // stray byte after a number
    "{\"k\": \"\xe2\x82\"}",                                                // truncated 3-byte sequence
    "{\"k\": \"\xc0\xaf\"}",                                                // overlong encoding of '/'
    "{\"k\": \"\xed\xa0\x80\"}",                                            // UTF-16 surrogate as UTF-8
    std::string("{\"k\": \"a\0b\"}", 12),                                   // NUL inside a string
    "\xef\xbb\xbf{\"k\": 1}\x80",                                           // BOM, then a stray byte
};

const json kWire = {{"c", {0.042, 0.055, 0.055}}, {"L", 0.82}};

json with(json base, const json& extra) {
  for (const auto& [k, v] : extra.items()) base[k] = v;
  return base;
}

/// Every bad line, then `good`: one error per bad line, then a result; exit code 2.
json expect_errors_then_result(const std::string& args, const json& good) {
  std::vector<std::string> input = kBadLines;
  input.push_back(good.dump());
  const Run r = run_cli(args, input);
  EXPECT_EQ(r.exit_code, 2) << args;
  EXPECT_TRUE(r.parse_error.empty()) << args << ": an answer is not valid JSON/UTF-8: " << r.parse_error;
  EXPECT_EQ(r.raw.size(), input.size()) << args << ": every line must be answered";
  if (r.lines.size() != input.size()) return json();
  for (std::size_t i = 0; i + 1 < input.size(); ++i) {
    EXPECT_TRUE(r.lines[i].contains("error") && r.lines[i].at("error").is_string())
        << args << " line " << i << ": " << r.raw[i];
  }
  const json& last = r.lines.back();
  EXPECT_FALSE(last.contains("error")) << args << ": " << r.raw.back();
  return last;
}

json forward_good() { return with(kWire, {{"a", {0.03, 0.1, 0.05, -0.6, 0.4, -0.2}}, {"points", 11}}); }

TEST(CliJsonLinesBytes, ModelForwardAnswersEveryLineAfterBytesThatAreNotUtf8) {
  const json out = expect_errors_then_result("model forward", forward_good());
  ASSERT_TRUE(out.contains("points"));
  EXPECT_EQ(out.at("points").size(), 11U);
  EXPECT_EQ(out.at("tip").size(), 4U);
}

TEST(CliJsonLinesBytes, ModelShootFitAndSimEquilibriumToo) {
  const json fwd = expect_errors_then_result("model forward", forward_good());
  ASSERT_TRUE(fwd.contains("tip") && fwd.contains("points"));
  const json seed = {0.0315, 0.105, 0.0525, -0.63, 0.42, -0.21};  // 5 % off

  const json sh =
      expect_errors_then_result("model shoot", with(kWire, {{"b", fwd.at("tip")}, {"seed", seed}}));
  ASSERT_TRUE(sh.contains("a"));
  EXPECT_TRUE(sh.at("converged").get<bool>());
  EXPECT_NEAR(sh.at("a")[3].get<double>(), -0.6, 1e-6);

  const json fit = expect_errors_then_result("model fit", with(kWire, {{"markers", fwd.at("points")}}));
  ASSERT_TRUE(fit.contains("a"));
  EXPECT_LT(fit.at("rms").get<double>(), 1e-5);

  const json eq = expect_errors_then_result(
      "sim equilibrium",
      with(kWire,
           {{"rho_a", 0.05}, {"gravity", {0, 0, 0}}, {"b", fwd.at("tip")}, {"seed", seed}, {"points", 11}}));
  ASSERT_TRUE(eq.contains("a"));
  EXPECT_NEAR(eq.at("a")[3].get<double>(), -0.6, 1e-5);
}

}  // namespace
