#pragma once
/// @file Service base: every ftwire process runs through run_service(), which gives it YAML
/// configuration plus command-line flags, a DDS participant, health at 1 Hz, logging, orderly
/// SIGINT/SIGTERM shutdown and documented exit codes.
///
/// Exit codes (all services):
///   0  clean shutdown (including on SIGINT/SIGTERM)
///   1  runtime failure after start (the log says why)
///   2  bad command line or configuration (one line naming the key and the file)
///   3  middleware failure (DDS participant or endpoints could not be created)
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "ftwire/config/config.hpp"
#include "ftwire/dds/health.hpp"
#include "ftwire/dds/participant.hpp"

namespace ftwire::service {

enum ExitCode : int { kExitOk = 0, kExitRuntime = 1, kExitConfig = 2, kExitMiddleware = 3 };

/// What a running service gets from the base.
struct Context {
  std::shared_ptr<dds::Participant> participant;
  dds::HealthPublisher* health = nullptr;
  config::Config config;  ///< the service's own section (`<name>:` in the file)
  const std::atomic<bool>* stop_requested = nullptr;
  bool stopping() const { return stop_requested->load(); }
};

class Service {
 public:
  virtual ~Service() = default;
  /// Process name, e.g. "ftwire-sensing"; also the config section and the health name.
  virtual std::string name() const = 0;
  /// One line describing what the service consumes and produces (printed at start).
  virtual std::string describe() const = 0;
  /// Adds service-specific flags (they override the config file).
  virtual void add_options(CLI::App& /*app*/) {}
  /// Reads the service's section; throws config::ConfigError on a bad or missing key.
  virtual void configure(const config::Config& section) = 0;
  /// Creates publishers/subscribers and threads; throws std::runtime_error on failure.
  virtual void start(Context& ctx) = 0;
  /// Called about every `tick()` while running; return false to stop with kExitRuntime.
  virtual bool tick(Context& /*ctx*/) { return true; }
  virtual std::chrono::milliseconds tick_period() const { return std::chrono::milliseconds(100); }
  /// Stops threads and releases endpoints; called once before exit.
  virtual void stop() {}
};

/// Parses flags, loads configuration, runs the service until SIGINT/SIGTERM; returns an exit code.
int run_service(Service& service, int argc, char** argv);

/// Reads the common `dds:` section (domain_id, profiles_file, discovery_server, security).
dds::ParticipantConfig participant_config(const config::Config& dds_section, const std::string& name);

}  // namespace ftwire::service
