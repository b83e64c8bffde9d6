#include "ftwire/dds/qos.hpp"

namespace ftwire::dds {
namespace {
namespace fd = eprosima::fastdds::dds;

eprosima::fastrtps::Duration_t seconds(double s) { return eprosima::fastrtps::Duration_t(s); }

/// Applies one role's policies to any QoS type with the common policy accessors.
template <class Q>
void apply(Q& q, Role role, const QosOptions& opt) {
  switch (role) {
    case Role::kSensorStream:
      q.reliability().kind = fd::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
      q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
      q.history().depth = opt.sensor_depth;
      break;
    case Role::kCommand:
      q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
      q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      q.deadline().period = seconds(opt.command_deadline_s);
      break;
    case Role::kLatched:
      q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fd::TRANSIENT_LOCAL_DURABILITY_QOS;
      q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      break;
    case Role::kReliable:
      q.reliability().kind = fd::RELIABLE_RELIABILITY_QOS;
      q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
      q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 32;
      break;
    case Role::kHealth:
      q.reliability().kind = fd::BEST_EFFORT_RELIABILITY_QOS;
      q.durability().kind = fd::VOLATILE_DURABILITY_QOS;
      q.history().kind = fd::KEEP_LAST_HISTORY_QOS;
      q.history().depth = 1;
      q.liveliness().kind = fd::AUTOMATIC_LIVELINESS_QOS;
      q.liveliness().lease_duration = seconds(opt.liveliness_lease_s);
      q.liveliness().announcement_period = seconds(opt.liveliness_lease_s / 3.0);
      break;
  }
}
}  // namespace

/// History depth of a Health reader. Health is unkeyed and every service writes it, so a
/// reader's history is one queue for all writers: keep-last 1 there loses a report whenever two
/// services' reports arrive between two takes (seen: one service at 0.25 Hz of its 1 Hz). The
/// writers keep only their newest report.
constexpr int kHealthReaderDepth = 64;

fd::DataWriterQos writer_qos(Role role, const QosOptions& opt) {
  fd::DataWriterQos q = fd::DATAWRITER_QOS_DEFAULT;
  apply(q, role, opt);
  if (role == Role::kSensorStream || role == Role::kHealth) {
    // Sensor data goes out from the calling thread: no extra hop through the async thread.
    q.publish_mode().kind = fd::SYNCHRONOUS_PUBLISH_MODE;
  }
  return q;
}

fd::DataReaderQos reader_qos(Role role, const QosOptions& opt) {
  fd::DataReaderQos q = fd::DATAREADER_QOS_DEFAULT;
  apply(q, role, opt);
  if (role == Role::kHealth) q.history().depth = kHealthReaderDepth;
  return q;
}

fd::TopicQos topic_qos(Role role, const QosOptions& opt) {
  fd::TopicQos q = fd::TOPIC_QOS_DEFAULT;
  apply(q, role, opt);
  return q;
}

const char* role_name(Role role) {
  switch (role) {
    case Role::kSensorStream:
      return "sensor";
    case Role::kCommand:
      return "command";
    case Role::kLatched:
      return "latched";
    case Role::kReliable:
      return "reliable";
    case Role::kHealth:
      return "health";
  }
  return "?";
}

}  // namespace ftwire::dds
