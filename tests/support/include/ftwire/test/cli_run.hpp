#pragma once
/// @file Running the built `ftwire` CLI from an e2e test: exit code, stdout and stderr, the last
/// JSON line of stdout, and the one-line error check of the CLI's contract.
#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/time_scale.hpp"

namespace ftwire::test {

/// What one `ftwire …` run gave: exit code (-1 when killed after the timeout), stdout, stderr.
struct CliRun {
  int rc = -1;
  std::string out, err;
};

/// Runs `ftwire args…` to its end (killed after `timeout` × time_scale()).
inline CliRun run_cli(std::vector<std::string> args,
                      std::chrono::milliseconds timeout = std::chrono::seconds(100)) {
  args.insert(args.begin(), binary("ftwire"));
  ChildProcess p(args);
  CliRun r;
  const auto rc = p.wait(scaled(timeout));
  r.rc = rc ? *rc : -1;
  if (!rc) p.terminate();
  r.out = p.stdout_text();
  r.err = p.stderr_text();
  return r;
}

/// `a` followed by `b`.
inline std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// The last non-empty line of `out`, parsed as JSON (throws if it is not JSON).
inline nlohmann::ordered_json last_json(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return nlohmann::ordered_json::parse(last);
}

/// True when `err` is exactly one non-empty line (the CLI's error contract).
inline bool one_line(const std::string& err) {
  return !err.empty() && std::count(err.begin(), err.end(), '\n') == 1;
}

}  // namespace ftwire::test
