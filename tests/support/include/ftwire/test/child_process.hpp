#pragma once
/// @file A child process for integration tests: started with argv, stdout and stderr captured to
/// files, waited for with a timeout, and always terminated (SIGTERM, then SIGKILL) on destruction
/// so a failing test never leaves a process behind.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ftwire::test {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with the given arguments and extra environment "K=V" entries.
  explicit ChildProcess(std::vector<std::string> argv, std::vector<std::string> env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// Exit code if the process ended within `timeout` (128 + signal if killed), else nothing.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  /// Sends a signal (SIGTERM by default).
  void signal(int sig);
  /// SIGTERM, wait up to `grace`, then SIGKILL. Returns the exit code.
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));
  bool running();
  std::string stdout_text() const;
  std::string stderr_text() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string out_path_;
  std::string err_path_;
};

/// Path of a built binary (FTWIRE_BIN_DIR/<name>).
std::string binary(const std::string& name);
/// A fresh temporary directory for one test.
std::string temp_dir(const std::string& tag);

}  // namespace ftwire::test
