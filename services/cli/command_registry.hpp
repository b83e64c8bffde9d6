#pragma once
/// @file Self-registration of `ftwire` subcommands. Each file in commands/ registers one
/// subcommand with FTWIRE_COMMAND; main() builds the CLI11 app from the registry.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

namespace ftwire::cli {

/// Adds a subcommand to `app` and returns a callable that runs it (returns the exit code)
/// when the subcommand was selected.
using CommandSetup = std::function<std::function<int()>(CLI::App& app)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace ftwire::cli

#define FTWIRE_CONCAT_INNER(a, b) a##b
#define FTWIRE_CONCAT(a, b) FTWIRE_CONCAT_INNER(a, b)
/// FTWIRE_COMMAND("name", [](CLI::App& app) -> std::function<int()> { ... });
/// (variadic so that commas inside the setup lambda, e.g. in a capture list, need no parentheses)
#define FTWIRE_COMMAND(name, ...) \
  static const ::ftwire::cli::CommandRegistrar FTWIRE_CONCAT(ftwire_command_, __LINE__)(name, __VA_ARGS__)
