#pragma once
/// @file Test-side names for ftwire::process::ChildProcess, plus the path of built binaries.
#include <string>

#include "ftwire/process/child_process.hpp"

namespace ftwire::test {

using process::ChildProcess;
using process::temp_dir;

/// Path of a built binary (FTWIRE_BIN_DIR/<name>).
std::string binary(const std::string& name);

}  // namespace ftwire::test
