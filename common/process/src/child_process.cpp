#include "ftwire/process/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace ftwire::process {

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
int decode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }
}  // namespace

std::string executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string temp_dir(const std::string& tag) {
  std::string templ = (std::filesystem::temp_directory_path() / ("ftwire-" + tag + "-XXXXXX")).string();
  if (mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return templ;
}

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::vector<std::string>& env,
                           const std::string& log_dir, const std::string& log_name) {
  const std::string dir = log_dir.empty() ? temp_dir("child") : log_dir;
  out_path_ = dir + "/" + log_name + ".stdout";
  err_path_ = dir + "/" + log_name + ".stderr";
  // Everything the child needs is prepared before fork(): after it only async-signal-safe calls.
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<std::string> envs;
  for (char** e = environ; *e != nullptr; ++e) envs.emplace_back(*e);
  envs.insert(envs.end(), env.begin(), env.end());
  std::vector<char*> envp;
  envp.reserve(envs.size() + 1);
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int out_fd = open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  int report[2] = {-1, -1};  // exec failure reported through a close-on-exec pipe
  if (out_fd < 0 || err_fd < 0 || null_fd < 0 || pipe2(report, O_CLOEXEC) != 0) {
    for (int fd : {out_fd, err_fd, null_fd, report[0], report[1]}) {
      if (fd >= 0) close(fd);
    }
    throw std::runtime_error("cannot start " + argv[0] + ": cannot open its log files in " + dir);
  }
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ == 0) {
    // The child dies with its parent (also when the parent is SIGKILLed), so an interrupted
    // demo or test never leaves services running on its DDS domain.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);
    dup2(null_fd, 0);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    execve(args[0], args.data(), envp.data());
    const int e = errno;
    [[maybe_unused]] const auto n = write(report[1], &e, sizeof e);
    _exit(127);
  }
  close(out_fd);
  close(err_fd);
  close(null_fd);
  close(report[1]);
  int child_errno = 0;
  const auto got = read(report[0], &child_errno, sizeof child_errno);
  close(report[0]);
  const int rc = pid_ < 0 ? errno : (got == static_cast<ssize_t>(sizeof child_errno) ? child_errno : 0);
  if (rc != 0 && pid_ > 0) {
    waitpid(pid_, nullptr, 0);
    exit_code_ = 127;
  }
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
}

ChildProcess::~ChildProcess() {
  if (!exit_code_) terminate(std::chrono::milliseconds(3000));
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (exit_code_) return exit_code_;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_code_ = decode(status);
      return exit_code_;
    }
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void ChildProcess::signal(int sig) {
  if (!exit_code_) kill(pid_, sig);
}

bool ChildProcess::running() { return !wait(std::chrono::milliseconds(0)).has_value(); }

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (exit_code_) return *exit_code_;
  kill(pid_, SIGTERM);
  if (auto rc = wait(grace)) return *rc;
  kill(pid_, SIGKILL);
  return wait(std::chrono::milliseconds(5000)).value_or(-1);
}

std::string ChildProcess::stdout_text() const { return slurp(out_path_); }
std::string ChildProcess::stderr_text() const { return slurp(err_path_); }

}  // namespace ftwire::process
