/// ftwire: the operator CLI. One binary, one subcommand per file in commands/.
#include <algorithm>
#include <iostream>

#include "command_registry.hpp"
#include "ftwire/version.hpp"

namespace ftwire::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}
}  // namespace ftwire::cli

int main(int argc, char** argv) {
  CLI::App app{"ftwire: elastic-wire manipulation from force/torque sensing"};
  app.set_version_flag("--version", std::string("ftwire ") + ftwire::kVersion);
  app.require_subcommand(1);
  auto& registry = ftwire::cli::command_registry();
  std::sort(registry.begin(), registry.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
  for (auto& entry : registry) {
    auto* sub = app.add_subcommand(entry.name);
    runners.emplace_back(sub, entry.setup(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  for (auto& [sub, run] : runners) {
    if (sub->parsed()) {
      try {
        return run();
      } catch (const std::exception& e) {
        std::cerr << "ftwire " << sub->get_name() << ": " << e.what() << "\n";
        return 1;
      }
    }
  }
  return 1;
}
