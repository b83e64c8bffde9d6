#pragma once
/// @file QoS presets by role (DESIGN.md §4). Fast DDS 2.9 defaults differ from ROS 2's, so every
/// writer and reader of ftwire gets its QoS from here, set explicitly.
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>

namespace ftwire::dds {

enum class Role {
  kSensorStream,  ///< best-effort, volatile, keep-last 8: newest data wins, no retransmission
  kCommand,       ///< reliable, volatile, keep-last 1, deadline: a restarted peer never replays it
  kLatched,       ///< reliable, transient-local, keep-last 1: late joiners get the current value
  kReliable,      ///< reliable, volatile, keep-last 32: requests, replies, status, events
  kHealth,        ///< best-effort, volatile, keep-last 1 (readers: 64), automatic liveliness
};

struct QosOptions {
  double command_deadline_s = 1.0;  ///< kCommand: deadline between samples (s)
  double liveliness_lease_s = 3.0;  ///< kHealth: liveliness lease (s)
  int sensor_depth = 8;             ///< kSensorStream history depth
};

eprosima::fastdds::dds::DataWriterQos writer_qos(Role role, const QosOptions& opt = {});
eprosima::fastdds::dds::DataReaderQos reader_qos(Role role, const QosOptions& opt = {});
eprosima::fastdds::dds::TopicQos topic_qos(Role role, const QosOptions& opt = {});
const char* role_name(Role role);

}  // namespace ftwire::dds
