#include "ftwire/dds/participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/utils/IPLocator.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <sstream>
#include <vector>

namespace ftwire::dds {
namespace fd = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

std::optional<std::string> ParticipantConfig::validate() const {
  if (domain_id < 0 || domain_id > 232) {
    return "domain_id " + std::to_string(domain_id) + " out of range 0..232";
  }
  if (name.empty()) return std::string("participant name is empty");
  if (!profiles_file.empty() && !std::filesystem::exists(profiles_file)) {
    return "profiles file '" + profiles_file + "' does not exist";
  }
  if (!discovery_server.empty()) {
    std::stringstream ss(discovery_server);
    std::string item;
    while (std::getline(ss, item, ';')) {
      const auto colon = item.rfind(':');
      if (colon == std::string::npos || colon == 0 || colon + 1 >= item.size()) {
        return "discovery_server entry '" + item + "' is not host:port";
      }
    }
  }
  if (security.enabled) {
    const std::vector<std::pair<const char*, const std::string*>> files = {
        {"identity_ca", &security.identity_ca}, {"identity_certificate", &security.identity_certificate},
        {"private_key", &security.private_key}, {"permissions_ca", &security.permissions_ca},
        {"governance", &security.governance},   {"permissions", &security.permissions}};
    for (const auto& [key, path] : files) {
      if (path->empty() || !std::filesystem::exists(*path)) {
        return std::string("security.") + key + " file '" + *path + "' does not exist";
      }
    }
  }
  return std::nullopt;
}

namespace {
/// Adds discovery servers as a client (the server GUID prefix follows the ROS_DISCOVERY_SERVER
/// convention: server i has prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41).
bool add_discovery_servers(const std::string& spec, fd::DomainParticipantQos& qos, std::string* error) {
  auto& disc = qos.wire_protocol().builtin.discovery_config;
  disc.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
  std::stringstream ss(spec);
  std::string item;
  int index = 0;
  while (std::getline(ss, item, ';')) {
    const auto colon = item.rfind(':');
    const std::string host = item.substr(0, colon);
    const int port = std::stoi(item.substr(colon + 1));
    rtps::RemoteServerAttributes server;
    std::ostringstream prefix;
    prefix << "44.53." << std::hex << (index < 16 ? "0" : "") << index << ".5f.45.50.52.4f.53.49.4d.41";
    server.ReadguidPrefix(prefix.str().c_str());
    rtps::Locator_t locator;
    if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(locator, host)) {
      *error = "discovery server host '" + host + "' is not an IPv4 address";
      return false;
    }
    locator.port = static_cast<uint32_t>(port);
    server.metatrafficUnicastLocatorList.push_back(locator);
    disc.m_DiscoveryServers.push_back(server);
    ++index;
  }
  return true;
}

void add_security(const SecurityConfig& s, fd::DomainParticipantQos& qos) {
  auto& props = qos.properties().properties();
  auto add = [&](const std::string& k, const std::string& v) { props.emplace_back(k, v); };
  add("dds.sec.auth.plugin", "builtin.PKI-DH");
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file:" + s.identity_ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file:" + s.identity_certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file:" + s.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file:" + s.permissions_ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file:" + s.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file:" + s.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
}  // namespace

std::shared_ptr<Participant> Participant::create(const ParticipantConfig& config, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  if (auto bad = config.validate()) {
    *error = *bad;
    return nullptr;
  }
  auto* factory = fd::DomainParticipantFactory::get_instance();
  if (!config.profiles_file.empty()) {
    if (factory->load_XML_profiles_file(config.profiles_file) != ReturnCode_t::RETCODE_OK) {
      *error = "cannot load Fast DDS profiles file '" + config.profiles_file + "'";
      return nullptr;
    }
  }
  fd::DomainParticipantQos qos;
  factory->get_default_participant_qos(qos);
  qos.name(config.name);
  if (!config.discovery_server.empty() && !add_discovery_servers(config.discovery_server, qos, error)) {
    return nullptr;
  }
  if (config.security.enabled) add_security(config.security, qos);

  std::shared_ptr<Participant> self(new Participant(config));
  self->participant_ = factory->create_participant(static_cast<fd::DomainId_t>(config.domain_id), qos);
  if (self->participant_ == nullptr) {
    *error = "cannot create DDS participant on domain " + std::to_string(config.domain_id) +
             (config.security.enabled ? " (check the security files)" : "");
    return nullptr;
  }
  self->publisher_ = self->participant_->create_publisher(fd::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(fd::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr) {
    *error = "cannot create DDS publisher/subscriber";
    return nullptr;
  }
  return self;
}

fd::Topic* Participant::topic(std::string_view name, const fd::TypeSupport& type, Role role) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) {
    return it->second->get_type_name() == type.get_type_name() ? it->second : nullptr;
  }
  if (participant_->find_type(type.get_type_name()).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) return nullptr;
  }
  fd::Topic* t = participant_->create_topic(std::string(name), type.get_type_name(), topic_qos(role));
  if (t != nullptr) topics_.emplace(std::string(name), t);
  return t;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Endpoints were deleted by their owners (they hold a shared_ptr to this object).
  if (publisher_ != nullptr) participant_->delete_publisher(publisher_);
  if (subscriber_ != nullptr) participant_->delete_subscriber(subscriber_);
  for (auto& [name, t] : topics_) participant_->delete_topic(t);
  participant_->delete_contained_entities();
  fd::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace ftwire::dds
