#pragma once
/// @file A supervised child process: started with argv, stdout and stderr captured to files,
/// waited for with a timeout, and always terminated (SIGTERM, then SIGKILL) on destruction so a
/// failing test or an interrupted demo never leaves a process behind.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace ftwire::process {

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with the given arguments and extra environment "K=V" entries.
  /// stdout/stderr go to files in `log_dir` (a fresh temporary directory if empty), named
  /// `<log_name>.stdout` / `.stderr`.
  explicit ChildProcess(std::vector<std::string> argv, const std::vector<std::string>& env = {},
                        const std::string& log_dir = "", const std::string& log_name = "child");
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
  const std::string& stdout_path() const { return out_path_; }
  const std::string& stderr_path() const { return err_path_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_code_;
  std::string out_path_;
  std::string err_path_;
};

/// A fresh temporary directory, /tmp/ftwire-<tag>-XXXXXX.
std::string temp_dir(const std::string& tag);
/// Directory of the running executable (/proc/self/exe), to find sibling binaries.
std::string executable_dir();

}  // namespace ftwire::process
