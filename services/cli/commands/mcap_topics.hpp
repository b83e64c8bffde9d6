#pragma once
/// @file The bus ↔ MCAP glue of `ftwire record --mcap` and `ftwire replay`: the recorded `rt/`
/// topics (DDS topic, rosidl type, QoS role), a message ↔ CDR bytes as Fast DDS serialises it
/// (4-byte encapsulation header first, what ROS 2 bags store), the recording sink (one channel
/// per topic, ROS 2 profile), and typed republishers for the replay.
#include <fastdds/rtps/common/SerializedPayload.h>
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/mcap/ros2_profile.hpp"
#include "ftwire/mcap/ros2msg.hpp"
#include "ftwire/mcap/writer.hpp"
#include "ftwire/version.hpp"

namespace ftwire::cli::mcap_topics {

/// CDR bytes of a message (encapsulation header first). Empty if Fast DDS refuses it.
template <class PST>
std::vector<std::uint8_t> to_cdr(const typename PST::type& m) {
  PST pst;
  auto* p = const_cast<typename PST::type*>(
      &m);  // NOLINT(cppcoreguidelines-pro-type-const-cast): serialize does not modify
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pst.getSerializedSizeProvider(p)());
  if (!pst.serialize(p, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

/// Message from CDR bytes; false when they do not deserialise as this type.
template <class PST>
bool from_cdr(std::span<const std::uint8_t> data, typename PST::type& m) {
  if (data.size() < 4 || data.size() > (1U << 30)) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(data.size()));
  std::memcpy(payload.data, data.data(), data.size());
  payload.length = static_cast<std::uint32_t>(data.size());
  PST pst;
  return pst.deserialize(&payload, &m);
}

/// The rosidl name of a PubSubType's message ("wire_msgs/msg/WireState").
template <class PST>
std::string type_of() {
  return mcap::ros2::type_name(PST().getName());
}

/// Republishes CDR messages of one topic (replay).
class Republisher {
 public:
  virtual ~Republisher() = default;
  /// false when the bytes do not deserialise or the middleware refuses the sample.
  virtual bool publish(std::span<const std::uint8_t> cdr) = 0;
  /// Only deserialises (checks a recording before anything is published).
  [[nodiscard]] virtual bool check(std::span<const std::uint8_t> cdr) const = 0;
  [[nodiscard]] virtual int matched() const = 0;
};

template <class PST>
class TypedRepublisher final : public Republisher {
 public:
  TypedRepublisher(const std::shared_ptr<dds::Participant>& p, std::string_view topic, dds::Role role)
      : pub_(p, topic, role) {}
  bool publish(std::span<const std::uint8_t> cdr) override {
    typename PST::type m;
    if (!from_cdr<PST>(cdr, m)) return false;
    if constexpr (std::is_same_v<PST, wire_msgs::msg::WireStatePubSubType>) m.source("replay");
    return pub_.publish(m);
  }
  [[nodiscard]] bool check(std::span<const std::uint8_t> cdr) const override {
    typename PST::type m;
    return from_cdr<PST>(cdr, m);
  }
  [[nodiscard]] int matched() const override { return pub_.matched(); }

 private:
  dds::Publisher<PST> pub_;
};

/// One recorded topic.
struct Topic {
  std::string_view dds_topic;  ///< "rt/wire/ft"
  std::string type;            ///< "wire_msgs/msg/WireState"
  dds::Role role;
  std::function<std::unique_ptr<Republisher>(const std::shared_ptr<dds::Participant>&)> republisher;
};

template <class PST>
Topic topic(std::string_view name, dds::Role role) {
  return {name, type_of<PST>(), role, [name, role](const std::shared_ptr<dds::Participant>& p) {
            return std::unique_ptr<Republisher>(new TypedRepublisher<PST>(p, name, role));
          }};
}

/// Every topic `ftwire record` records (the recorder's BusTap subscribes to the same ones).
inline const std::vector<Topic>& recorded_topics() {
  namespace t = dds::topics;
  using dds::Role;
  static const std::vector<Topic> kTopics = {
      topic<wire_msgs::msg::WireStatePubSubType>(t::kWireState, Role::kSensorStream),
      topic<geometry_msgs::msg::WrenchStampedPubSubType>(t::kRawWrench, Role::kSensorStream),
      topic<wire_msgs::msg::ArmStatePubSubType>(t::kArmState, Role::kSensorStream),
      topic<wire_msgs::msg::MarkerSetPubSubType>(t::kMarkers, Role::kSensorStream),
      topic<wire_msgs::msg::WireShapePubSubType>(t::kShape, Role::kSensorStream),
      topic<wire_msgs::msg::WireParamsPubSubType>(t::kParams, Role::kLatched),
  };
  return kTopics;
}

inline const Topic* find_topic(std::string_view dds_topic) {
  for (const auto& t : recorded_topics())
    if (t.dds_topic == dds_topic) return &t;
  return nullptr;
}

/// The recorder's MCAP side: one channel per recorded topic (ROS topic name, ros2msg schema, cdr,
/// offered QoS), messages appended as they come. Not thread-safe (the recorder holds its lock).
class McapSink {
 public:
  std::optional<std::string> open(const std::string& path) {
    mcap::WriterOptions o;
    o.library = std::string("ftwire ") + kVersion;
    if (auto e = writer_.open(path, o)) return e;
    for (const auto& t : recorded_topics()) {
      const auto schema = mcap::project_messages().schema(t.type);
      if (!schema)
        return "no ros2msg schema for " + t.type;  // a build defect (idl/ and the PubSubTypes disagree)
      const bool latched = t.role == dds::Role::kLatched;
      const auto id = writer_.add_schema(t.type, std::string(mcap::ros2::kSchemaEncoding), *schema);
      channels_[t.dds_topic] = writer_.add_channel(
          id, mcap::ros2::ros_topic(t.dds_topic), std::string(mcap::ros2::kMessageEncoding),
          {{"offered_qos_profiles", mcap::ros2::offered_qos_yaml(latched, latched, latched ? 1 : 8)}});
    }
    return writer_.flush();
  }
  /// Appends one message (log time: now, receive time; publish time: the writer's source stamp).
  template <class PST>
  std::optional<std::string> write(std::string_view dds_topic, const typename PST::type& m,
                                   std::int64_t log_ns, std::int64_t publish_ns) {
    const auto ch = channels_.at(dds_topic);
    const auto cdr = to_cdr<PST>(m);
    if (cdr.empty()) return "cannot serialise a message of " + std::string(dds_topic);
    return writer_.write(ch, sequence_[ch]++, static_cast<std::uint64_t>(log_ns),
                         static_cast<std::uint64_t>(publish_ns > 0 ? publish_ns : log_ns), cdr);
  }
  std::optional<std::string> flush() { return writer_.flush(); }
  std::optional<std::string> close() { return writer_.close(); }
  [[nodiscard]] std::uint64_t messages() const { return writer_.messages(); }
  [[nodiscard]] bool is_open() const { return writer_.is_open(); }

 private:
  mcap::Writer writer_;
  std::map<std::string_view, std::uint16_t> channels_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
};

}  // namespace ftwire::cli::mcap_topics
