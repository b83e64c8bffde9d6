/// The service base in a real process: --help, bad or missing configuration (one line naming
/// the key and the file, exit code 2), health visible to `ftwire status`, clean exit on SIGTERM
/// and SIGINT, and the resident-memory budget of a service without LibTorch.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/domains.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;

std::string write_file(const std::string& text) {
  const std::string path = temp_dir("probe") + "/probe.yaml";
  std::ofstream(path) << text;
  return path;
}

/// Runs the probe to completion (it must exit by itself) and returns (code, stderr).
std::pair<int, std::string> run_to_exit(std::vector<std::string> args) {
  args.insert(args.begin(), binary("ftwire-probe"));
  ChildProcess p(args);
  const auto rc = p.wait(20s);
  EXPECT_TRUE(rc.has_value()) << "probe did not exit";
  return {rc.value_or(-1), p.stderr_text()};
}

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(ServiceBase, HelpExitsZero) {
  ChildProcess p({binary("ftwire-probe"), "--help"});
  ASSERT_EQ(p.wait(10s), 0);
  EXPECT_NE(p.stdout_text().find("--config"), std::string::npos);
  EXPECT_NE(p.stdout_text().find("--domain"), std::string::npos);
}

TEST(ServiceBase, MissingConfigFileIsOneLineAndExitCode2) {
  const auto [rc, err] = run_to_exit({"--config", "/nonexistent/probe.yaml"});
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("/nonexistent/probe.yaml"), std::string::npos) << err;
}

TEST(ServiceBase, BadValueNamesKeyAndFile) {
  const std::string path = write_file("ftwire-probe:\n  rate_hz: fast\n");
  const auto [rc, err] = run_to_exit({"--config", path});
  EXPECT_EQ(rc, 2);
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("key 'ftwire-probe.rate_hz'"), std::string::npos) << err;
  EXPECT_NE(err.find(path), std::string::npos) << err;
}

TEST(ServiceBase, OutOfRangeUnknownKeyAndBadDomainAreRefused) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"ftwire-probe:\n  rate_hz: 1e9\n", "ftwire-probe.rate_hz"},
           {"ftwire-probe:\n  rate_hz: 10\n  rat_hz: 3\n", "ftwire-probe.rat_hz"},
           {"dds:\n  domain_id: 900\n", "dds.domain_id"},
           {"dds:\n  security:\n    enabled: true\n", "dds.security.identity_ca"},
           {"ftwire-prob:\n  rate_hz: 10\n", "ftwire-prob"}}) {
    const std::string path = write_file(text);
    const auto [rc, err] = run_to_exit({"--config", path});
    EXPECT_EQ(rc, 2) << text;
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << err;
  }
  const std::string malformed = write_file("ftwire-probe: [1, 2\n");
  const auto [rc, err] = run_to_exit({"--config", malformed});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(err.find("malformed YAML"), std::string::npos) << err;
  const auto [rc2, err2] = run_to_exit({"--domain", "999"});
  EXPECT_EQ(rc2, 2) << err2;
}

TEST(ServiceBase, HealthIsVisibleToStatusAndSignalsStopCleanly) {
  const std::string path = write_file("dds:\n  domain_id: " + std::to_string(domain::kServiceBase) +
                                      "\nftwire-probe:\n  rate_hz: 100\n");
  for (int sig : {SIGTERM, SIGINT}) {
    ChildProcess probe({binary("ftwire-probe"), "--config", path});
    // `ftwire status` listens 3 s from its own start, beside a probe starting at the same time: on
    // a loaded machine (a CI run, two tests at once) the first health report can come later, and
    // status then rightly exits 1 with an empty table. Ask again, up to three times.
    nlohmann::json table = nlohmann::json::array();
    std::string last_output;
    for (int attempt = 0; attempt < 3 && table.empty(); ++attempt) {
      ChildProcess status({binary("ftwire"), "status", "--json", "--wait", "3", "--domain",
                           std::to_string(domain::kServiceBase)});
      const auto rc = status.wait(20s);
      ASSERT_TRUE(rc.has_value() && (*rc == 0 || *rc == 1)) << status.stdout_text() << status.stderr_text();
      last_output = status.stdout_text() + status.stderr_text();
      if (*rc == 0) table = nlohmann::json::parse(status.stdout_text());
    }
    ASSERT_EQ(table.size(), 1u) << table.dump() << " " << last_output;
    EXPECT_EQ(table[0]["service"], "ftwire-probe");
    EXPECT_EQ(table[0]["state"], "ok");
    EXPECT_EQ(table[0]["pid"], probe.pid());
    EXPECT_LT(table[0]["rss_mib"].get<double>(), 64.0) << "service without LibTorch over its memory budget";
    EXPECT_GT(table[0]["rate_in"].get<double>(), 20.0);

    probe.signal(sig);
    const auto rc = probe.wait(10s);
    ASSERT_TRUE(rc.has_value()) << "probe did not stop on signal " << sig;
    EXPECT_EQ(*rc, 0) << probe.stderr_text();
    EXPECT_NE(probe.stderr_text().find(sig == SIGINT ? "SIGINT" : "SIGTERM"), std::string::npos);
    EXPECT_NE(probe.stderr_text().find("stopped"), std::string::npos);
  }
}

TEST(ServiceBase, StatusWithNoServiceExitsOne) {
  ChildProcess status(
      {binary("ftwire"), "status", "--wait", "0.5", "--domain", std::to_string(domain::kServiceBase + 1)});
  EXPECT_EQ(status.wait(20s), 1);
  EXPECT_NE(status.stdout_text().find("no ftwire services"), std::string::npos);
}

}  // namespace
}  // namespace ftwire::test
