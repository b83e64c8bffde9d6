#include "ftwire/mcap/ros2_profile.hpp"

namespace ftwire::mcap::ros2 {

std::string type_name(std::string_view dds) {
  // Drop the "dds_::" module and the trailing underscore fastddsgen -typeros2 adds, then :: → /.
  std::string_view v = dds;
  std::string out;
  out.reserve(v.size());
  const auto p = v.find("::dds_::");
  const bool ros2 = p != std::string_view::npos;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (ros2 && i == p + 2) i += 6;  // skip "dds_::"
    if (v.substr(i, 2) == "::") {
      out.push_back('/');
      ++i;
    } else if (!(ros2 && i + 1 == v.size() && v[i] == '_')) {
      out.push_back(v[i]);
    }
  }
  return out;
}

// (Built with append: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string here.)
std::string ros_topic(std::string_view dds_topic) {
  if (dds_topic.substr(0, 3) != "rt/") return std::string(dds_topic);
  std::string s(1, '/');
  s.append(dds_topic.substr(3));
  return s;
}

std::string dds_topic(std::string_view ros_topic) {
  if (ros_topic.substr(0, 3) == "rt/") return std::string(ros_topic);
  std::string s = !ros_topic.empty() && ros_topic[0] == '/' ? "rt" : "rt/";
  s.append(ros_topic);
  return s;
}

std::string offered_qos_yaml(bool reliable, bool transient_local, int depth) {
  // rmw enums: history 1 keep-last; reliability 1 reliable, 2 best effort; durability 1
  // transient local, 2 volatile; liveliness 1 automatic. Durations: "infinite" as rmw writes it.
  const std::string inf = "\n    sec: 2147483647\n    nsec: 4294967295";
  return "- history: 1\n  depth: " + std::to_string(depth) + "\n  reliability: " + (reliable ? "1" : "2") +
         "\n  durability: " + (transient_local ? "1" : "2") + "\n  deadline:" + inf + "\n  lifespan:" + inf +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + inf +
         "\n  avoid_ros_namespace_conventions: false\n";
}

}  // namespace ftwire::mcap::ros2
