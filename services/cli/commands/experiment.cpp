/// `ftwire experiment <name>`: the thesis experiments over the whole simulated system
/// (commands/experiment_*.cpp register them).
#include <algorithm>
#include <memory>

#include "command_registry.hpp"
#include "system/experiments.hpp"

namespace ftwire::cli {

namespace system {
std::vector<CommandEntry>& experiment_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}
}  // namespace system

namespace {

using Runners = std::vector<std::pair<CLI::App*, std::function<int()>>>;

FTWIRE_COMMAND("experiment", [](CLI::App& app) -> std::function<int()> {
  app.description("Run an experiment of the thesis over the simulated system (control, plan)");
  app.require_subcommand(1);
  auto& registry = system::experiment_registry();
  std::sort(registry.begin(), registry.end(), [](const auto& x, const auto& y) { return x.name < y.name; });
  auto runners = std::make_shared<Runners>();
  for (auto& entry : registry) {
    auto* sub = app.add_subcommand(entry.name);
    runners->emplace_back(sub, entry.setup(*sub));
  }
  return [runners] {
    for (auto& [sub, run] : *runners) {
      if (sub->parsed()) return run();
    }
    return 2;
  };
});

}  // namespace
}  // namespace ftwire::cli
