#pragma once
/// @file DDS flags shared by the CLI subcommands that talk to services.
#include <CLI/CLI.hpp>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "ftwire/dds/participant.hpp"

namespace ftwire::cli {

struct DdsOptions {
  /// Domain id; default from $FTWIRE_DOMAIN, else 0.
  int domain = std::getenv("FTWIRE_DOMAIN") != nullptr ? std::atoi(std::getenv("FTWIRE_DOMAIN")) : 0;
  std::string discovery_server;
  std::string profiles_file;
  /// deploy/security/make-pki.sh folder: DDS Security with the operator's identity (empty = off).
  std::string secure;

  void add_to(CLI::App& app) {
    app.add_option("-d,--domain", domain, "DDS domain id (default $FTWIRE_DOMAIN or 0)")
        ->check(CLI::Range(0, 232));
    app.add_option("--discovery-server", discovery_server, "discovery server host:port");
    app.add_option("--profiles", profiles_file, "Fast DDS XML profiles file");
    app.add_option("--secure", secure,
                   "DDS Security with the operator identity (ftwire-operator) of this make-pki.sh folder");
  }
  std::shared_ptr<dds::Participant> make_participant(const std::string& name) const {
    dds::ParticipantConfig pc;
    pc.domain_id = domain;
    pc.name = name;
    pc.discovery_server = discovery_server;
    pc.profiles_file = profiles_file;
    if (!secure.empty()) pc.security = dds::security_from_dir(secure, dds::kOperatorIdentity);
    std::string error;
    auto p = dds::Participant::create(pc, &error);
    if (!p) throw std::runtime_error("middleware error: " + error);
    return p;
  }
};

}  // namespace ftwire::cli
