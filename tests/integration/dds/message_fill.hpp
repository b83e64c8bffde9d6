#pragma once
/// @file Fills every field of every message type with seed-dependent, non-default values, so a
/// round trip that drops or garbles any field (including sequences and strings) is detected.
#include <builtin_interfaces/msg/DurationPubSubTypes.h>
#include <builtin_interfaces/msg/TimePubSubTypes.h>
#include <geometry_msgs/msg/PointPubSubTypes.h>
#include <geometry_msgs/msg/PosePubSubTypes.h>
#include <geometry_msgs/msg/PoseStampedPubSubTypes.h>
#include <geometry_msgs/msg/QuaternionPubSubTypes.h>
#include <geometry_msgs/msg/Vector3PubSubTypes.h>
#include <geometry_msgs/msg/WrenchPubSubTypes.h>
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <nav_msgs/msg/PathPubSubTypes.h>
#include <sensor_msgs/msg/CompressedImagePubSubTypes.h>
#include <std_msgs/msg/ColorRGBAPubSubTypes.h>
#include <std_msgs/msg/HeaderPubSubTypes.h>
#include <visualization_msgs/msg/MarkerPubSubTypes.h>
#include <visualization_msgs/msg/MeshFilePubSubTypes.h>
#include <visualization_msgs/msg/UVCoordinatePubSubTypes.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/EventPubSubTypes.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/ObstaclePubSubTypes.h>
#include <wire_msgs/msg/PlanRequestPubSubTypes.h>
#include <wire_msgs/msg/PlanResultPubSubTypes.h>
#include <wire_msgs/msg/ScenePubSubTypes.h>
#include <wire_msgs/msg/ServiceCommandPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/TaskStatusPubSubTypes.h>
#include <wire_msgs/msg/WaypointPubSubTypes.h>
#include <wire_msgs/msg/WireParamsPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <array>
#include <cstdint>
#include <string>
#include <tuple>

namespace ftwire::test {

/// Deterministic value source (splitmix64).
struct Filler {
  std::uint64_t state;
  explicit Filler(std::uint64_t seed) : state(seed * 0x9E3779B97F4A7C15ULL + 1) {}
  std::uint64_t u64() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double d() { return static_cast<double>(u64() % 2000001) / 1000.0 - 1000.0 + 0.125; }
  float f() { return static_cast<float>(d()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u64() % 200000) - 100000; }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u64() % 4000000000ULL) + 1; }
  std::uint8_t u8() { return static_cast<std::uint8_t>(u64() % 250 + 1); }
  bool b() { return true; }  // default is false, so true proves the field travelled
  std::string s() { return "s-" + std::to_string(u64() % 100000) + "-\xc3\xa9\xe2\x82\xac"; }  // UTF-8 too
  std::size_t n() { return static_cast<std::size_t>(u64() % 5 + 2); }  // sequence length 2..6
  template <std::size_t N>
  std::array<double, N> arr() {
    std::array<double, N> a{};
    for (auto& x : a) x = d();
    return a;
  }
};

inline void fill(builtin_interfaces::msg::Time& m, Filler& r) {
  m.sec(r.i32());
  m.nanosec(r.u32() % 1000000000u + 1);
}
inline void fill(builtin_interfaces::msg::Duration& m, Filler& r) {
  m.sec(r.i32());
  m.nanosec(r.u32() % 1000000000u + 1);
}
inline void fill(std_msgs::msg::Header& m, Filler& r) {
  fill(m.stamp(), r);
  m.frame_id(r.s());
}
inline void fill(std_msgs::msg::ColorRGBA& m, Filler& r) {
  m.r(r.f());
  m.g(r.f());
  m.b(r.f());
  m.a(r.f());
}
inline void fill(geometry_msgs::msg::Vector3& m, Filler& r) {
  m.x(r.d());
  m.y(r.d());
  m.z(r.d());
}
inline void fill(geometry_msgs::msg::Point& m, Filler& r) {
  m.x(r.d());
  m.y(r.d());
  m.z(r.d());
}
inline void fill(geometry_msgs::msg::Quaternion& m, Filler& r) {
  m.x(r.d());
  m.y(r.d());
  m.z(r.d());
  m.w(r.d());
}
inline void fill(geometry_msgs::msg::Pose& m, Filler& r) {
  fill(m.position(), r);
  fill(m.orientation(), r);
}
inline void fill(geometry_msgs::msg::PoseStamped& m, Filler& r) {
  fill(m.header(), r);
  fill(m.pose(), r);
}
inline void fill(geometry_msgs::msg::Wrench& m, Filler& r) {
  fill(m.force(), r);
  fill(m.torque(), r);
}
inline void fill(geometry_msgs::msg::WrenchStamped& m, Filler& r) {
  fill(m.header(), r);
  fill(m.wrench(), r);
}
template <class T>
void fill_seq(std::vector<T>& v, Filler& r) {
  v.resize(r.n());
  for (auto& x : v) fill(x, r);
}
inline void fill_bytes(std::vector<std::uint8_t>& v, Filler& r) {
  v.resize(r.n() * 7);
  for (auto& x : v) x = r.u8();
}
inline void fill(nav_msgs::msg::Path& m, Filler& r) {
  fill(m.header(), r);
  fill_seq(m.poses(), r);
}
inline void fill(sensor_msgs::msg::CompressedImage& m, Filler& r) {
  fill(m.header(), r);
  m.format(r.s());
  fill_bytes(m.data(), r);
}
inline void fill(visualization_msgs::msg::UVCoordinate& m, Filler& r) {
  m.u(r.f());
  m.v(r.f());
}
inline void fill(visualization_msgs::msg::MeshFile& m, Filler& r) {
  m.filename(r.s());
  fill_bytes(m.data(), r);
}
inline void fill(visualization_msgs::msg::Marker& m, Filler& r) {
  fill(m.header(), r);
  m.ns(r.s());
  m.id(r.i32());
  m.type(r.i32());
  m.action(r.i32());
  fill(m.pose(), r);
  fill(m.scale(), r);
  fill(m.color(), r);
  fill(m.lifetime(), r);
  m.frame_locked(r.b());
  fill_seq(m.points(), r);
  fill_seq(m.colors(), r);
  m.texture_resource(r.s());
  fill(m.texture(), r);
  fill_seq(m.uv_coordinates(), r);
  m.text(r.s());
  m.mesh_resource(r.s());
  fill(m.mesh_file(), r);
  m.mesh_use_embedded_materials(r.b());
}
inline void fill(wire_msgs::msg::WireState& m, Filler& r) {
  fill(m.header(), r);
  m.a(r.arr<6>());
  m.source(r.s());
  m.flags(r.u32());
  m.seq(r.u64());
  fill(m.raw_stamp(), r);
}
inline void fill(wire_msgs::msg::WireParams& m, Filler& r) {
  fill(m.header(), r);
  m.c(r.arr<3>());
  m.length(r.d());
  m.sigma_c(r.arr<3>());
  m.sigma_length(r.d());
  m.samples(r.u32());
  m.converged(r.b());
  m.method(r.s());
}
inline void fill(wire_msgs::msg::WireShape& m, Filler& r) {
  fill(m.header(), r);
  fill_seq(m.points(), r);
  fill_seq(m.frames(), r);
  m.stable(r.b());
  m.singular(r.b());
  fill(m.predicted_b(), r);
  m.model(r.s());
  m.source_sequence(r.u64());
  fill(m.raw_stamp(), r);
  m.a(r.arr<6>());
  m.point_std().resize(r.n());
  for (auto& x : m.point_std()) x = r.d();
}
inline void fill(wire_msgs::msg::ArmState& m, Filler& r) {
  fill(m.header(), r);
  fill(m.base_world(), r);
  fill(m.second_world(), r);
  fill(m.b(), r);
  m.moving(r.b());
  m.last_command_id(r.u64());
  m.status(r.s());
}
inline void fill(wire_msgs::msg::GripperCommand& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  fill(m.target(), r);
  m.max_linear_speed(r.d());
  m.max_angular_speed(r.d());
}
inline void fill(wire_msgs::msg::MarkerSet& m, Filler& r) {
  fill(m.header(), r);
  fill_seq(m.markers(), r);
  m.ordered(r.b());
}
inline void fill(wire_msgs::msg::Obstacle& m, Filler& r) {
  m.id(r.s());
  m.kind(r.u8());
  fill(m.pose(), r);
  fill(m.size(), r);
  m.radius(r.d());
  m.length(r.d());
}
inline void fill(wire_msgs::msg::Scene& m, Filler& r) {
  fill(m.header(), r);
  m.revision(r.u64());
  fill_seq(m.obstacles(), r);
}
inline void fill(wire_msgs::msg::Waypoint& m, Filler& r) {
  m.a(r.arr<6>());
  fill(m.b(), r);
  fill_seq(m.shape(), r);
}
inline void fill(wire_msgs::msg::PlanRequest& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.start(r.arr<6>());
  m.goal_kind(r.u8());
  m.goal_wrench(r.arr<6>());
  fill_seq(m.goal_shape(), r);
  m.use_latched_scene(r.b());
  fill(m.scene(), r);
  m.time_limit(r.d());
  m.planner(r.s());
  m.waypoints(r.u32());
  m.seed(r.u64());
}
inline void fill(wire_msgs::msg::PlanResult& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.success(r.b());
  m.reason(r.s());
  fill_seq(m.waypoints(), r);
  m.planning_time(r.d());
  m.path_length(r.d());
  m.planner(r.s());
}
inline void fill(wire_msgs::msg::TaskRequest& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.kind(r.u8());
  m.goal_wrench(r.arr<6>());
  fill_seq(m.path(), r);
  m.gain(r.d());
  m.tolerance(r.d());
  m.max_steps(r.u32());
}
inline void fill(wire_msgs::msg::TaskStatus& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.state(r.u8());
  m.progress(r.d());
  m.error(r.d());
  m.step(r.u32());
  m.waypoint(r.u32());
  m.reason(r.s());
}
inline void fill(wire_msgs::msg::Health& m, Filler& r) {
  fill(m.header(), r);
  m.service(r.s());
  m.host(r.s());
  m.pid(r.u32());
  m.state(r.u8());
  m.rate_in(r.d());
  m.rate_out(r.d());
  m.last_error(r.s());
  m.rss_mib(r.d());
  m.cpu_percent(r.d());
  m.uptime(r.d());
  m.version(r.s());
  m.peers(r.u32());
  m.peers_unauthenticated({r.s(), r.s()});
}
inline void fill(wire_msgs::msg::Event& m, Filler& r) {
  fill(m.header(), r);
  m.kind(r.u8());
  m.source(r.s());
  m.text(r.s());
  m.wrench_jump(r.arr<6>());
  m.value(r.d());
}
inline void fill(wire_msgs::msg::ServiceCommand& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.target(r.s());
  m.verb(r.s());
  m.argument(r.s());
}
inline void fill(wire_msgs::msg::ServiceReply& m, Filler& r) {
  fill(m.header(), r);
  m.request_id(r.u64());
  m.client(r.s());
  m.service(r.s());
  m.ok(r.b());
  m.message(r.s());
}
inline void fill(wire_msgs::msg::WireTruth& m, Filler& r) {
  fill(m.header(), r);
  m.a(r.arr<6>());
  fill_seq(m.points(), r);
  fill(m.b(), r);
  m.stable(r.b());
  m.in_contact(r.b());
  m.c(r.arr<3>());
  m.length(r.d());
}

/// Every message type, as its PubSubType, with a short name for topics.
template <class PST>
struct Tag {
  using type = PST;
  const char* name;
};
inline auto all_message_types() {
  using namespace builtin_interfaces::msg;
  using namespace std_msgs::msg;
  using namespace geometry_msgs::msg;
  using namespace nav_msgs::msg;
  using namespace sensor_msgs::msg;
  using namespace visualization_msgs::msg;
  using namespace wire_msgs::msg;
  return std::make_tuple(
      Tag<TimePubSubType>{"Time"}, Tag<DurationPubSubType>{"Duration"}, Tag<HeaderPubSubType>{"Header"},
      Tag<ColorRGBAPubSubType>{"ColorRGBA"}, Tag<Vector3PubSubType>{"Vector3"}, Tag<PointPubSubType>{"Point"},
      Tag<QuaternionPubSubType>{"Quaternion"}, Tag<PosePubSubType>{"Pose"},
      Tag<PoseStampedPubSubType>{"PoseStamped"}, Tag<WrenchPubSubType>{"Wrench"},
      Tag<WrenchStampedPubSubType>{"WrenchStamped"}, Tag<PathPubSubType>{"Path"},
      Tag<CompressedImagePubSubType>{"CompressedImage"}, Tag<UVCoordinatePubSubType>{"UVCoordinate"},
      Tag<MeshFilePubSubType>{"MeshFile"}, Tag<MarkerPubSubType>{"Marker"},
      Tag<WireStatePubSubType>{"WireState"}, Tag<WireParamsPubSubType>{"WireParams"},
      Tag<WireShapePubSubType>{"WireShape"}, Tag<ArmStatePubSubType>{"ArmState"},
      Tag<GripperCommandPubSubType>{"GripperCommand"}, Tag<MarkerSetPubSubType>{"MarkerSet"},
      Tag<ObstaclePubSubType>{"Obstacle"}, Tag<ScenePubSubType>{"Scene"}, Tag<WaypointPubSubType>{"Waypoint"},
      Tag<PlanRequestPubSubType>{"PlanRequest"}, Tag<PlanResultPubSubType>{"PlanResult"},
      Tag<TaskRequestPubSubType>{"TaskRequest"}, Tag<TaskStatusPubSubType>{"TaskStatus"},
      Tag<HealthPubSubType>{"Health"}, Tag<EventPubSubType>{"Event"},
      Tag<ServiceCommandPubSubType>{"ServiceCommand"}, Tag<ServiceReplyPubSubType>{"ServiceReply"},
      Tag<WireTruthPubSubType>{"WireTruth"});
}

}  // namespace ftwire::test
