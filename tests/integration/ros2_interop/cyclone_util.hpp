#pragma once
/// @file What the Cyclone DDS programs of this folder share: QoS by ftwire's roles (as a ROS 2
/// node would set them with rclcpp's QoS profiles), a typed reader that takes every sample, and
/// the few pose operations they need. Cyclone's C API only: nothing of Fast DDS or ftwire.
#include <dds/dds.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace ftwire::interop {

/// ftwire's QoS roles (common/dds/qos.hpp), spelled in Cyclone's API.
enum class Role { kSensor, kCommand, kLatched, kReliable, kHealth };

/// History depth of a Health reader (as ftwire's, common/dds/src/qos.cpp).
inline constexpr int kHealthReaderDepth = 64;

/// QoS of a reader or writer of `role`. A writer of kCommand offers the 1 s deadline ftwire's
/// command readers request: without it (DDS default: infinite) they never match.
inline dds_qos_t* qos(Role role) {
  dds_qos_t* q = dds_create_qos();
  switch (role) {
    case Role::kSensor:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 8);
      break;
    case Role::kCommand:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      dds_qset_deadline(q, DDS_SECS(1));
      break;
    case Role::kLatched:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case Role::kReliable:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 32);
      break;
    case Role::kHealth:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
  }
  return q;
}

/// Exits with one line when a Cyclone call failed (negative return code).
inline dds_entity_t check(dds_entity_t e, const char* what) {
  if (e < 0) {
    std::fprintf(stderr, "cyclone: %s failed: %s\n", what, dds_strretcode(-e));
    std::exit(3);
  }
  return e;
}

inline dds_entity_t topic(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name) {
  return check(dds_create_topic(participant, desc, name, nullptr, nullptr), name);
}

inline dds_entity_t writer(dds_entity_t participant, dds_entity_t topic, Role role) {
  dds_qos_t* q = qos(role);
  const dds_entity_t w = check(dds_create_writer(participant, topic, q, nullptr), "create writer");
  dds_delete_qos(q);
  return w;
}

/// Seconds on the steady clock.
inline double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Wall-clock time as builtin_interfaces/Time fields.
inline void wall_stamp(std::int32_t* sec, std::uint32_t* nanosec) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  *sec = static_cast<std::int32_t>(ns / 1000000000);
  *nanosec = static_cast<std::uint32_t>(ns % 1000000000);
}

/// A reader of T that takes every available sample and hands it to `on_sample` with the
/// arrival time (steady clock, s). Counts the samples it took.
template <class T>
class Reader {
 public:
  Reader(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* name, Role role,
         std::function<void(const T&, double)> on_sample)
      : name_(name), on_sample_(std::move(on_sample)) {
    dds_qos_t* q = qos(role == Role::kCommand ? Role::kReliable : role);  // readers request no deadline
    if (role == Role::kCommand) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    // Health is unkeyed and every service writes it: a reader's keep-last 1 would be one slot
    // for all of them, and two reports arriving between two takes would lose one.
    if (role == Role::kHealth) dds_qset_history(q, DDS_HISTORY_KEEP_LAST, kHealthReaderDepth);
    reader_ = check(dds_create_reader(participant, topic(participant, desc, name), q, nullptr), name);
    dds_delete_qos(q);
  }
  /// Takes what is there; returns the number of valid samples taken.
  int poll() {
    constexpr int kMax = 64;
    std::array<void*, kMax> samples{};
    std::array<dds_sample_info_t, kMax> infos{};
    int total = 0;
    while (true) {
      samples[0] = nullptr;  // loan
      const dds_return_t n = dds_take(reader_, samples.data(), infos.data(), kMax, kMax);
      if (n <= 0) break;
      const double t = now_s();
      for (int i = 0; i < n; ++i) {
        if (!infos[static_cast<std::size_t>(i)].valid_data) continue;
        ++count_;
        ++total;
        info_ = &infos[static_cast<std::size_t>(i)];
        on_sample_(*static_cast<const T*>(samples[static_cast<std::size_t>(i)]), t);
        info_ = nullptr;
      }
      dds_return_loan(reader_, samples.data(), n);
      if (n < kMax) break;
    }
    return total;
  }
  [[nodiscard]] long count() const { return count_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] dds_entity_t entity() const { return reader_; }
  /// The sample info of the sample being handed to `on_sample` (nullptr outside the callback).
  [[nodiscard]] const dds_sample_info_t* info() const { return info_; }

 private:
  std::string name_;
  std::function<void(const T&, double)> on_sample_;
  dds_entity_t reader_ = 0;
  long count_ = 0;
  const dds_sample_info_t* info_ = nullptr;
};

// ---------------------------------------------------------------- poses (unit quaternions)

struct Quat {
  double w = 1, x = 0, y = 0, z = 0;
};
struct Pose {
  std::array<double, 3> p{};
  Quat q;
};

inline Quat mul(const Quat& a, const Quat& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
inline Quat conj(const Quat& a) { return {a.w, -a.x, -a.y, -a.z}; }
inline double norm(const Quat& a) { return std::sqrt(a.w * a.w + a.x * a.x + a.y * a.y + a.z * a.z); }
inline std::array<double, 3> rotate(const Quat& q, const std::array<double, 3>& v) {
  const Quat r = mul(mul(q, Quat{0, v[0], v[1], v[2]}), conj(q));
  return {r.x, r.y, r.z};
}
inline Pose compose(const Pose& a, const Pose& b) {
  const auto t = rotate(a.q, b.p);
  return {{a.p[0] + t[0], a.p[1] + t[1], a.p[2] + t[2]}, mul(a.q, b.q)};
}
inline Pose inverse(const Pose& a) {
  const Quat qi = conj(a.q);
  const auto t = rotate(qi, a.p);
  return {{-t[0], -t[1], -t[2]}, qi};
}
inline double distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}
/// Rotation angle between two orientations (rad).
inline double angle(const Quat& a, const Quat& b) {
  const Quat d = mul(conj(a), b);
  return 2.0 * std::atan2(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z), std::abs(d.w));
}
/// Spherical interpolation from a to b by fraction s ∈ [0, 1].
inline Quat slerp(Quat a, const Quat& b, double s) {
  double dot = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (dot < 0) {
    a = {-a.w, -a.x, -a.y, -a.z};
    dot = -dot;
  }
  if (dot > 0.9995) {
    Quat r{a.w + s * (b.w - a.w), a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
    const double n = norm(r);
    return {r.w / n, r.x / n, r.y / n, r.z / n};
  }
  const double th = std::acos(dot);
  const double sa = std::sin((1 - s) * th) / std::sin(th);
  const double sb = std::sin(s * th) / std::sin(th);
  return {sa * a.w + sb * b.w, sa * a.x + sb * b.x, sa * a.y + sb * b.y, sa * a.z + sb * b.z};
}

/// geometry_msgs/Pose (any generated struct with position and orientation) ↔ Pose.
template <class P>
Pose from_msg(const P& m) {
  return {{m.position.x, m.position.y, m.position.z},
          {m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z}};
}
template <class P>
void to_msg(const Pose& p, P* m) {
  m->position.x = p.p[0];
  m->position.y = p.p[1];
  m->position.z = p.p[2];
  m->orientation.w = p.q.w;
  m->orientation.x = p.q.x;
  m->orientation.y = p.q.y;
  m->orientation.z = p.q.z;
}

/// Parses "x1,x2,…" into exactly n numbers; exits 2 with one line otherwise.
inline std::vector<double> numbers(const std::string& s, std::size_t n, const char* what) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t end = s.find(',', pos);
    const std::string item = s.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    char* rest = nullptr;
    const double x = std::strtod(item.c_str(), &rest);
    if (item.empty() || *rest != '\0' || !std::isfinite(x)) break;
    v.push_back(x);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  if (v.size() != n) {
    std::fprintf(stderr, "%s: expected %zu comma-separated numbers, got '%s'\n", what, n, s.c_str());
    std::exit(2);
  }
  return v;
}

}  // namespace ftwire::interop
