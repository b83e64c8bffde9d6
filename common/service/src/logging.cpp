#include "ftwire/service/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace ftwire::service {

bool setup_logging(const std::string& name, const std::string& level) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") return false;
  auto logger = spdlog::stderr_color_mt(name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  logger->set_level(lvl);
  spdlog::set_default_logger(logger);
  return true;
}

}  // namespace ftwire::service
