#pragma once
/// @file Registry of `ftwire experiment <name>` subcommands: each commands/experiment_*.cpp
/// registers one with FTWIRE_EXPERIMENT; commands/experiment.cpp adds them under `experiment`.
#include <string>
#include <vector>

#include "command_registry.hpp"

namespace ftwire::cli::system {

std::vector<CommandEntry>& experiment_registry();

struct ExperimentRegistrar {
  ExperimentRegistrar(std::string name, CommandSetup setup) {
    experiment_registry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace ftwire::cli::system

/// FTWIRE_EXPERIMENT("name", [](CLI::App& app) -> std::function<int()> { ... });
#define FTWIRE_EXPERIMENT(name, setup)                                                                      \
  static const ::ftwire::cli::system::ExperimentRegistrar FTWIRE_CONCAT(ftwire_experiment_, __LINE__)(name, \
                                                                                                      setup)
