#pragma once
/// @file spdlog set-up shared by services and the CLI (stderr, one line per record).
#include <spdlog/spdlog.h>

#include <string>

namespace ftwire::service {

/// Configures the default logger: pattern "[time] [name] [level] msg" on stderr; `level` is one
/// of trace, debug, info, warn, error, off. Returns false for an unknown level.
bool setup_logging(const std::string& name, const std::string& level);

}  // namespace ftwire::service
