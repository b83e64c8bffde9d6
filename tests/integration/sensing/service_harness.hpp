#pragma once
/// @file Helpers shared by the sensing and shape integration tests and the latency benchmark:
/// a test-side DDS participant, a config file writer and a service child process that is
/// waited for until its endpoints are up.
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "ftwire/dds/participant.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/test/child_process.hpp"

namespace ftwire::test {

/// A participant for the test process on `domain`; nullptr on failure (error in *error).
inline std::shared_ptr<dds::Participant> make_participant(int domain, const std::string& name,
                                                          std::string* error) {
  dds::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = name;
  return dds::Participant::create(pc, error);
}

/// Writes `text` to a fresh file `<tag>.yaml` and returns its path.
inline std::string write_config(const std::string& tag, const std::string& text) {
  const std::string path = temp_dir(tag) + "/" + tag + ".yaml";
  std::ofstream(path) << text;
  return path;
}

/// Polls `pred` every 5 ms until true or timeout; returns the last value.
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return pred();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

/// Runs `argv` to completion (it must exit by itself within 20 s) → (exit code, stderr).
inline std::pair<int, std::string> run_to_exit(const std::vector<std::string>& argv) {
  ChildProcess p(argv);
  const auto rc = p.wait(std::chrono::seconds(20));
  return {rc.value_or(-1), p.stderr_text()};
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n' ? 1 : 0;
  return n;
}

}  // namespace ftwire::test
