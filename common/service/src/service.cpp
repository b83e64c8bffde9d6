#include "ftwire/service/service.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>

#include <ctime>
#include <iostream>

#include "ftwire/service/logging.hpp"
#include "ftwire/version.hpp"

namespace ftwire::service {

dds::ParticipantConfig participant_config(const config::Config& s, const std::string& name) {
  s.allow_only({"domain_id", "profiles_file", "discovery_server", "security"});
  dds::ParticipantConfig pc;
  pc.name = name;
  pc.domain_id = static_cast<int>(s.number("domain_id", 0, 0, 232));
  pc.profiles_file = s.get<std::string>("profiles_file", "");
  pc.discovery_server = s.get<std::string>("discovery_server", "");
  const auto sec = s.section("security");
  sec.allow_only({"enabled", "dir", "identity", "identity_ca", "identity_certificate", "private_key",
                  "permissions_ca", "governance", "permissions"});
  // `dir` (a make-pki.sh folder) gives every file of `identity` (default: the service's name);
  // a key set explicitly wins over the folder's file. With `dir`, security is on unless
  // `enabled: false`.
  const auto dir = sec.get<std::string>("dir", "");
  pc.security.enabled = sec.get<bool>("enabled", !dir.empty());
  if (pc.security.enabled) {
    if (!dir.empty()) pc.security = dds::security_from_dir(dir, sec.get<std::string>("identity", name));
    const auto file = [&](const char* key, std::string& field) {
      field = dir.empty() ? sec.required<std::string>(key) : sec.get<std::string>(key, field);
    };
    file("identity_ca", pc.security.identity_ca);
    file("identity_certificate", pc.security.identity_certificate);
    file("private_key", pc.security.private_key);
    file("permissions_ca", pc.security.permissions_ca);
    file("governance", pc.security.governance);
    file("permissions", pc.security.permissions);
  }
  if (auto bad = pc.validate()) throw s.error("", *bad);
  return pc;
}

int run_service(Service& service, int argc, char** argv) {
  const std::string name = service.name();
  CLI::App app{service.describe(), name};
  app.set_version_flag("--version", name + " " + kVersion);
  std::string config_file;
  int domain = -1;
  std::string log_level = "info";
  std::string discovery;
  std::string secure;
  app.add_option("-c,--config", config_file, "YAML configuration file (sections: dds, " + name + ")");
  app.add_option("-d,--domain", domain, "DDS domain id (overrides dds.domain_id)")->check(CLI::Range(0, 232));
  app.add_option("--discovery-server", discovery,
                 "discovery server host:port (overrides dds.discovery_server)");
  app.add_option("--secure", secure,
                 "DDS Security with this service's identity in a deploy/security/make-pki.sh folder "
                 "(overrides dds.security)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off");
  service.add_options(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitConfig;
  }
  if (!setup_logging(name, log_level)) {
    std::cerr << name << ": unknown log level '" << log_level << "'\n";
    return kExitConfig;
  }

  // Block the stop signals in every thread (DDS threads inherit the mask); main waits for them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  dds::ParticipantConfig pc;
  config::Config section;
  try {
    const config::Config root =
        config_file.empty() ? config::Config() : config::Config::load_file(config_file);
    // One file may configure every service; any other top-level key is a typo.
    root.allow_only({"dds", "ftwire-sim", "ftwire-sensing", "ftwire-shape", "ftwire-identify", "ftwire-plan",
                     "ftwire-arm", "ftwire-probe", name});
    pc = participant_config(root.section("dds"), name);
    if (domain >= 0) pc.domain_id = domain;
    if (!discovery.empty()) pc.discovery_server = discovery;
    if (!secure.empty()) pc.security = dds::security_from_dir(secure, name);
    if (auto bad = pc.validate()) throw config::ConfigError("config error: " + *bad);
    // Discovery in the service's log: a peer that never matches is then visible as such.
    pc.on_discovery = [name](const std::string& line) { spdlog::info("{}: dds: {}", name, line); };
    section = root.section(name);
    service.configure(section);
  } catch (const config::ConfigError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return kExitConfig;
  }

  std::string error;
  auto participant = dds::Participant::create(pc, &error);
  if (!participant) {
    std::cerr << name << ": middleware error: " << error << "\n";
    return kExitMiddleware;
  }
  std::atomic<bool> stop{false};
  int rc = kExitOk;
  {
    std::unique_ptr<dds::HealthPublisher> health;
    Context ctx;
    try {
      health = std::make_unique<dds::HealthPublisher>(participant, name);
      ctx = Context{participant, health.get(), section, &stop};
      service.start(ctx);
    } catch (const std::exception& e) {
      std::cerr << name << ": cannot start: " << e.what() << "\n";
      service.stop();
      return kExitMiddleware;
    }
    health->set_state(dds::HealthState::kOk);
    spdlog::info("{} {} on DDS domain {}: {}", name, kVersion, pc.domain_id, service.describe());

    const auto period = service.tick_period();
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(period.count() / 1000);
    ts.tv_nsec = static_cast<long>((period.count() % 1000) * 1000000);
    while (true) {
      const int sig = sigtimedwait(&stop_signals, nullptr, &ts);
      if (sig == SIGINT || sig == SIGTERM) {
        spdlog::info("{}: received {}, stopping", name, sig == SIGINT ? "SIGINT" : "SIGTERM");
        break;
      }
      bool ok = false;
      try {
        ok = service.tick(ctx);
      } catch (const std::exception& e) {
        spdlog::error("{}: {}", name, e.what());
      }
      if (!ok) {
        rc = kExitRuntime;
        break;
      }
    }
    stop.store(true);
    health->set_state(dds::HealthState::kStopping);
    service.stop();
    health->stop();
  }
  spdlog::info("{}: stopped", name);
  return rc;
}

}  // namespace ftwire::service
