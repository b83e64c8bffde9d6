#include "ftwire/dds/participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <tinyxml2.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <filesystem>
#include <mutex>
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
  if (auto bad = security.validate()) return bad;
  return std::nullopt;
}

namespace {
namespace xml = eprosima::fastrtps::xmlparser;

constexpr const char* kProfilesEnv = "FASTRTPS_DEFAULT_PROFILES_FILE";

/// Fast DDS reports what is wrong with a profiles file (a syntax error, a transport_id or
/// profile name that another file already defined, which Fast DDS then skips) or with the
/// security files (a signature that does not verify, a certificate from another CA) only
/// through its log; its return codes say nothing. This consumer, registered once, collects the
/// errors of one log category (prefix "XML", "SECURITY") while a participant is being made.
class FastDdsErrors : public eprosima::fastdds::dds::LogConsumer {
 public:
  static FastDdsErrors& instance() {
    static FastDdsErrors* self = [] {
      auto owned = std::make_unique<FastDdsErrors>();
      FastDdsErrors* raw = owned.get();
      eprosima::fastdds::dds::Log::RegisterConsumer(std::move(owned));  // Fast DDS owns it
      return raw;
    }();
    return *self;
  }
  void begin(std::string category_prefix) {
    std::lock_guard lock(mutex_);
    prefix_ = std::move(category_prefix);
    capturing_ = true;
    errors_.clear();
  }
  /// Stops collecting; the first error (one line) or nothing.
  std::optional<std::string> end() {
    eprosima::fastdds::dds::Log::Flush();  // the log is asynchronous
    std::lock_guard lock(mutex_);
    capturing_ = false;
    if (errors_.empty()) return std::nullopt;
    return errors_.front();
  }
  void Consume(const eprosima::fastdds::dds::Log::Entry& entry) override {
    if (entry.kind != eprosima::fastdds::dds::Log::Error) return;
    const std::string category = entry.context.category != nullptr ? entry.context.category : "";
    std::string message = entry.message;
    for (char& c : message) c = (c == '\n' || c == '\r') ? ' ' : c;
    std::lock_guard lock(mutex_);
    if (capturing_ && category.rfind(prefix_, 0) == 0) errors_.push_back(message);
  }

 private:
  std::mutex mutex_;
  bool capturing_ = false;
  std::string prefix_;
  std::vector<std::string> errors_;
};

/// What makes `path` not well-formed XML (tinyxml2, the parser Fast DDS uses), or nothing; Fast
/// DDS itself only says "Error opening" then.
std::optional<std::string> xml_syntax_error(const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) == tinyxml2::XML_SUCCESS) return std::nullopt;
  return std::string(doc.ErrorName()) + " at line " + std::to_string(doc.ErrorLineNum());
}

/// Loads one XML profiles file into Fast DDS's (process-wide) profile registry; a file loaded
/// before under the same name is not parsed again. `shown` names it in the message.
bool load_profiles_file(const std::string& path, const std::string& shown, std::string* error) {
  const std::string what = "Fast DDS profiles file " + shown;
  if (!std::filesystem::is_regular_file(path)) {
    *error = what + " does not exist";
    return false;
  }
  auto& log = FastDdsErrors::instance();
  log.begin("XML");
  const auto ret = xml::XMLProfileManager::loadXMLFile(path);
  const auto logged = log.end();
  if (ret == xml::XMLP_ret::XML_OK && !logged) return true;
  if (auto syntax = xml_syntax_error(path)) {
    *error = "cannot load " + what + ": not well-formed XML: " + *syntax;
  } else {
    *error = "cannot load " + what + ": " + logged.value_or("not a valid Fast DDS profiles document");
  }
  return false;
}

/// The participant QoS of the XML profiles: Fast DDS's default participant profile (the one
/// marked is_default_profile="true") after loading FASTRTPS_DEFAULT_PROFILES_FILE (and
/// ./DEFAULT_FASTRTPS_PROFILES.xml, as Fast DDS does) and then `profiles_file`, so a default
/// profile in `profiles_file` wins. Without any profile this is Fast DDS's built-in default.
/// Transports, interface whitelists, useBuiltinTransports and discovery settings all come from
/// here; it must be read after the files are loaded (Fast DDS applies the XML default itself
/// only to participants created with PARTICIPANT_QOS_DEFAULT).
bool profile_qos(const std::string& profiles_file, fd::DomainParticipantQos& qos, std::string* error) {
  static std::mutex mutex;  // the factory's default QoS and the XML registry are process-wide
  std::lock_guard lock(mutex);
  auto* factory = fd::DomainParticipantFactory::get_instance();
  const char* env = std::getenv(kProfilesEnv);
  const std::string env_file = env != nullptr ? env : "";
  const std::string env_shown = "'" + env_file + "' (" + kProfilesEnv + ")";
  // Fast DDS skips an unreadable FASTRTPS_DEFAULT_PROFILES_FILE with a log line and goes on with
  // its defaults (shared memory, every interface): refuse instead.
  if (!env_file.empty() && !std::filesystem::is_regular_file(env_file)) {
    *error = "Fast DDS profiles file " + env_shown + " does not exist";
    return false;
  }
  auto& log = FastDdsErrors::instance();
  log.begin("XML");
  factory->load_profiles();  // once per process: the environment's file, ./DEFAULT_FASTRTPS_PROFILES.xml
  const auto startup_error = log.end();
  // Fast DDS goes on after a failed FASTRTPS_DEFAULT_PROFILES_FILE: load it again (a file that
  // failed is parsed again) to know and to say which file it was.
  if (!env_file.empty() && !load_profiles_file(env_file, env_shown, error)) return false;
  if (startup_error) {  // then it came from the working directory's default file
    *error =
        "cannot load Fast DDS profiles file './DEFAULT_FASTRTPS_PROFILES.xml' (Fast DDS loads it from "
        "the working directory): " +
        *startup_error;
    return false;
  }
  if (!profiles_file.empty()) {
    // Fast DDS knows files by the name they were loaded under: the same file under two names
    // would be parsed twice and clash with itself.
    std::error_code ec;
    const bool is_env_file = !env_file.empty() && std::filesystem::equivalent(profiles_file, env_file, ec);
    const std::string canonical = std::filesystem::weakly_canonical(profiles_file, ec).string();
    if (!is_env_file && !load_profiles_file(canonical.empty() ? profiles_file : canonical,
                                            "'" + profiles_file + "'", error)) {
      return false;
    }
  }
  // Re-read the default participant profile now that every file is loaded.
  factory->set_default_participant_qos(fd::PARTICIPANT_QOS_DEFAULT);
  qos = factory->get_default_participant_qos();
  return true;
}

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
  add("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + s.identity_ca);
  add("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + s.identity_certificate);
  add("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + s.private_key);
  add("dds.sec.access.plugin", "builtin.Access-Permissions");
  add("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + s.permissions_ca);
  add("dds.sec.access.builtin.Access-Permissions.governance", "file://" + s.governance);
  add("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + s.permissions);
  add("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}
/// Fast DDS's shared-memory transport, finding a reader's port full, waits on the *sending*
/// thread for the reader's process to answer a health check: up to 1 s by default. So a consumer
/// killed with SIGKILL froze its producers for about a second (the simulator's ArmState and
/// ftwire-sensing's WireState, measured by `ftwire experiment faults`: kill→hold 1017 ms). Where
/// no profile chose the transports, the builtin pair (SHM, then UDPv4, as Fast DDS builds it) is
/// set here with that wait at kShmHealthCheckMs; a profile's transports are left as they are
/// (deploy/dds/profiles.xml sets the same value).
constexpr std::uint32_t kShmHealthCheckMs = 100;

void use_short_shm_health_check(fd::DomainParticipantQos& qos) {
  auto& t = qos.transport();
  if (!t.use_builtin_transports || !t.user_transports.empty()) return;
  auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
  shm->healthy_check_timeout_ms(kShmHealthCheckMs);
  t.user_transports.push_back(shm);
  t.user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  t.use_builtin_transports = false;
}

}  // namespace

/// Turns Fast DDS's participant-level callbacks into the one-line reports of
/// ParticipantConfig::on_discovery and keeps the table of remote participants behind peers().
/// Writers have no listener of their own, so their matches arrive here; readers report theirs
/// from Subscriber's listener.
class Participant::DiscoveryListener : public fd::DomainParticipantListener {
 public:
  DiscoveryListener(const Participant* owner, bool secure) : owner_(owner), secure_(secure) {}

  void on_participant_discovery(fd::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string prefix = to_string(info.info.m_guid.guidPrefix);
    const std::string name = info.info.m_participantName.to_string();
    const char* what = "discovered";
    {
      std::lock_guard lock(mutex_);
      switch (info.status) {
        case rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT: {
          auto& r = peers_[prefix];
          r.name = name;
          r.since = std::chrono::steady_clock::now();
          r.authenticated = r.authenticated || !secure_;  // the handshake may be reported first
          r.order = next_order_++;
          break;
        }
        case rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT:
          what = "removed";
          peers_.erase(prefix);
          break;
        case rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT:
          what = "dropped (lease expired)";
          peers_.erase(prefix);
          break;
        default:  // a changed QoS
          return;
      }
    }
    owner_->report_discovery("participant '" + name + "' (" + prefix + ") " + what);
  }
#if HAVE_SECURITY
  void onParticipantAuthentication(fd::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    const std::string prefix = to_string(info.guid.guidPrefix);
    const bool ok = info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT;
    std::string name;
    {
      std::lock_guard lock(mutex_);
      if (ok) {
        auto& r = peers_[prefix];
        r.authenticated = true;
        name = r.name;
      } else if (auto it = peers_.find(prefix); it != peers_.end()) {
        name = it->second.name;
        it->second.refused = true;
      }
    }
    owner_->report_discovery("participant " + (name.empty() ? std::string() : "'" + name + "' ") + "(" +
                             prefix + ") " + (ok ? "authenticated" : "refused by DDS Security"));
  }
#endif
  void on_publication_matched(fd::DataWriter* writer, const fd::PublicationMatchedStatus& s) override {
    owner_->report_discovery("writer " + writer->get_topic()->get_name() + ": " +
                             std::to_string(s.current_count) + " reader(s) matched (" +
                             (s.current_count_change >= 0 ? "+" : "") +
                             std::to_string(s.current_count_change) + ")");
  }

  std::vector<Peer> peers() const {
    const auto now = std::chrono::steady_clock::now();
    std::vector<std::pair<std::uint64_t, Peer>> ordered;
    {
      std::lock_guard lock(mutex_);
      for (const auto& [prefix, r] : peers_) {
        if (r.order == 0) continue;  // authenticated but not (yet) reported as discovered
        ordered.emplace_back(r.order,
                             Peer{r.name, prefix, std::chrono::duration<double>(now - r.since).count(),
                                  r.authenticated, r.refused});
      }
    }
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<Peer> out;
    out.reserve(ordered.size());
    for (auto& entry : ordered) out.push_back(std::move(entry.second));
    return out;
  }

 private:
  struct Record {
    std::string name;
    std::chrono::steady_clock::time_point since;
    bool authenticated = false;
    bool refused = false;
    std::uint64_t order = 0;  ///< discovery order; 0 until discovered
  };
  static std::string to_string(const rtps::GuidPrefix_t& p) {
    std::ostringstream s;
    s << p;
    return s.str();
  }
  const Participant* owner_;
  const bool secure_;
  mutable std::mutex mutex_;
  std::map<std::string, Record> peers_;
  std::uint64_t next_order_ = 1;
};

Participant::Participant(ParticipantConfig config)
    : config_(std::move(config)),
      listener_(std::make_unique<DiscoveryListener>(this, config_.security.enabled)) {}

std::vector<Peer> Participant::peers() const { return listener_->peers(); }

std::shared_ptr<Participant> Participant::create(const ParticipantConfig& config, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  if (auto bad = config.validate()) {
    *error = *bad;
    return nullptr;
  }
  // One participant at a time: the log capture of the profiles and security errors is process-wide.
  static std::mutex create_mutex;
  std::lock_guard create_lock(create_mutex);
  auto* factory = fd::DomainParticipantFactory::get_instance();
  // The profiles first (transports, whitelists, discovery); what the configuration sets in code
  // (name, discovery servers, security properties) goes on top and leaves the transports alone.
  fd::DomainParticipantQos qos;
  if (!profile_qos(config.profiles_file, qos, error)) return nullptr;
  use_short_shm_health_check(qos);
  qos.name(config.name);
  if (!config.discovery_server.empty() && !add_discovery_servers(config.discovery_server, qos, error)) {
    return nullptr;
  }
  if (config.security.enabled) add_security(config.security, qos);

  std::shared_ptr<Participant> self(new Participant(config));
  auto& log = FastDdsErrors::instance();
  log.begin("SECURITY");
  // Always listening (peers() and the health report need it); only the writers' matches come
  // through the mask, data callbacks stay with each reader.
  self->participant_ =
      factory->create_participant(static_cast<fd::DomainId_t>(config.domain_id), qos, self->listener_.get(),
                                  fd::StatusMask::publication_matched());
  const auto security_error = log.end();
  if (self->participant_ == nullptr) {
    *error = "cannot create DDS participant on domain " + std::to_string(config.domain_id);
    if (config.security.enabled) {
      *error += ": DDS Security refused its files (certificate '" + config.security.identity_certificate +
                "', permissions '" + config.security.permissions +
                "'): " + security_error.value_or("no reason given by Fast DDS");
    }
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
  participant_->set_listener(nullptr);  // no discovery reports during teardown
  // Endpoints were deleted by their owners (they hold a shared_ptr to this object).
  if (publisher_ != nullptr) participant_->delete_publisher(publisher_);
  if (subscriber_ != nullptr) participant_->delete_subscriber(subscriber_);
  for (auto& [name, t] : topics_) participant_->delete_topic(t);
  participant_->delete_contained_entities();
  fd::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

}  // namespace ftwire::dds
