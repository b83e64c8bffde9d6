#pragma once
/// @file A DDS domain participant built from configuration, owning its publisher, subscriber
/// and topics. Writers and readers (Publisher<>, Subscriber<>) hold a shared_ptr to it, so it
/// is destroyed last and in order: endpoints, topics, then the participant.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ftwire/dds/qos.hpp"
#include "ftwire/dds/security.hpp"

namespace ftwire::dds {

struct ParticipantConfig {
  int domain_id = 0;            ///< 0..232
  std::string name = "ftwire";  ///< participant name, shown by discovery tools
  /// Optional Fast DDS XML profiles file (deploy/dds/*.xml). Its participant profile marked
  /// is_default_profile="true" gives the transports, interface whitelist and discovery settings,
  /// loaded after the file FASTRTPS_DEFAULT_PROFILES_FILE names (which applies the same way, also
  /// without this key). Profiles are process-wide in Fast DDS: once loaded they stay the default
  /// of every later participant of the process.
  std::string profiles_file;
  /// Optional discovery server "host:port[;host:port]" (same syntax as ROS_DISCOVERY_SERVER),
  /// for networks without multicast.
  std::string discovery_server;
  SecurityConfig security;
  /// Optional observer of discovery, one line per event: a remote participant discovered, lost
  /// or dropped, authenticated or refused (DDS Security), and every change of the number of
  /// remote endpoints matched with one of ours ("reader rt/wire/params: 1 writer(s) matched").
  /// Called on the middleware's threads; what a service logs to tell a slow or failed discovery
  /// from a silent peer.
  std::function<void(const std::string&)> on_discovery;

  /// One-line description of the first invalid field, or nothing.
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// A remote participant as this one's discovery sees it.
struct Peer {
  std::string name;         ///< its participant name (ftwire services use their own name)
  std::string guid_prefix;  ///< RTPS GUID prefix, as Fast DDS prints it
  double age_s = 0.0;       ///< s since it was discovered
  /// DDS Security's handshake with it completed (always true without security).
  bool authenticated = true;
  /// DDS Security refused it (e.g. an identity from another CA): a stranger, not a stall.
  bool refused = false;
};

class Participant {
 public:
  /// Creates the participant; on failure returns nullptr and a one-line reason in *error (also
  /// when a profiles file, from the configuration or FASTRTPS_DEFAULT_PROFILES_FILE, is missing,
  /// does not parse or clashes with one loaded before, and when DDS Security refuses its files:
  /// then the reason is Fast DDS's first security error, e.g. a permissions document whose
  /// signature does not verify).
  static std::shared_ptr<Participant> create(const ParticipantConfig& config, std::string* error);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  eprosima::fastdds::dds::DomainParticipant* native() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  const ParticipantConfig& config() const { return config_; }
  /// Remote participants alive on the domain now, in discovery order.
  std::vector<Peer> peers() const;
  /// Passes one line to the configured discovery observer, if any.
  void report_discovery(const std::string& line) const {
    if (config_.on_discovery) config_.on_discovery(line);
  }

  /// The topic `name` of the given type, created on first use (the type registered then).
  /// Returns nullptr if the name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(std::string_view name, const eprosima::fastdds::dds::TypeSupport& type,
                                       Role role);

 private:
  class DiscoveryListener;
  explicit Participant(ParticipantConfig config);
  ParticipantConfig config_;
  std::unique_ptr<DiscoveryListener> listener_;  ///< reports to config_.on_discovery
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
};

}  // namespace ftwire::dds
