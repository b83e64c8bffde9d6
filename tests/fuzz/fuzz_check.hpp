#pragma once
/// @file Invariant checks of the fuzz harnesses: a violated check prints one line and aborts, so
/// libFuzzer records the input as a crash and the corpus replay test fails.
#include <cstdio>
#include <cstdlib>
#include <string>

namespace ftwire::fuzz {

[[noreturn]] inline void fail(const char* file, int line, const char* cond, const std::string& what) {
  std::fprintf(stderr, "%s:%d: fuzz check failed: %s: %s\n", file, line, cond, what.c_str());
  std::abort();
}

}  // namespace ftwire::fuzz

/// FTWIRE_FUZZ_CHECK(condition, message): aborts with `message` (a std::string expression) when
/// `condition` is false.
#define FTWIRE_FUZZ_CHECK(cond, msg) \
  ((cond) ? static_cast<void>(0) : ::ftwire::fuzz::fail(__FILE__, __LINE__, #cond, (msg)))
