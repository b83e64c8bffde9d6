#pragma once
/// @file A DDS domain participant built from configuration, owning its publisher, subscriber
/// and topics. Writers and readers (Publisher<>, Subscriber<>) hold a shared_ptr to it, so it
/// is destroyed last and in order: endpoints, topics, then the participant.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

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

  /// One-line description of the first invalid field, or nothing.
  [[nodiscard]] std::optional<std::string> validate() const;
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

  /// The topic `name` of the given type, created on first use (the type registered then).
  /// Returns nullptr if the name is already used with another type.
  eprosima::fastdds::dds::Topic* topic(std::string_view name, const eprosima::fastdds::dds::TypeSupport& type,
                                       Role role);

 private:
  explicit Participant(ParticipantConfig config) : config_(std::move(config)) {}
  ParticipantConfig config_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
};

}  // namespace ftwire::dds
