/// Unit tests of common/process: exit codes, captured output, termination, exec failure.
#include <gtest/gtest.h>

#include <chrono>

#include "ftwire/process/child_process.hpp"

namespace ftwire::process {
namespace {
using namespace std::chrono_literals;

TEST(ChildProcess, ExitCodeAndCapturedOutput) {
  ChildProcess p({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"});
  ASSERT_EQ(p.wait(10s), 3);
  EXPECT_EQ(p.stdout_text(), "out\n");
  EXPECT_EQ(p.stderr_text(), "err\n");
  EXPECT_FALSE(p.running());
}

TEST(ChildProcess, EnvironmentIsPassed) {
  ChildProcess p({"/bin/sh", "-c", "echo $FTWIRE_TEST_VALUE"}, {"FTWIRE_TEST_VALUE=42"});
  ASSERT_EQ(p.wait(10s), 0);
  EXPECT_EQ(p.stdout_text(), "42\n");
}

TEST(ChildProcess, TerminateStopsALongRunningChild) {
  ChildProcess p({"/bin/sleep", "30"});
  EXPECT_TRUE(p.running());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(p.terminate(5s), 128 + 15);  // SIGTERM
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 4s);
}

TEST(ChildProcess, MissingBinaryIsAOneLineErrorNotAHang) {
  try {
    ChildProcess p({"/nonexistent/ftwire-nothing"});
    FAIL() << "no error for a missing binary";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ftwire-nothing: No such file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ftwire::process
