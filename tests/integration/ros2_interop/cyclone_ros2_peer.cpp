/// A ROS 2 node's view of a running ftwire, from Cyclone DDS (the vendor of rmw_cyclonedds) with
/// types idlc generated from idl/ under rosidl's names: it subscribes to every rt/ topic ftwire
/// publishes and checks the decoded fields against invariants of the data (unit quaternions,
/// b = base_world⁻¹·second_world, inextensible shapes of length L, increasing sequence numbers,
/// the valid-flag rule of the IDL), measures the rates, reads the latched parameters as a late
/// joiner, then sends a GOTO TaskRequest and follows ftwire-arm executing it (TaskStatus echoing
/// its id, GripperCommands, the arm moving, the measured wrench reaching the goal).
///
/// usage: cyclone_ros2_peer --domain N --services a,b,… --goal t1,t2,t3,f1,f2,f3
///          --length L --points M --truth-c c1,c2,c3 [--rate topic=hz …] [--timeout s]
/// Prints one PASS/FAIL line per check and "N passed, M failed"; exit 0 iff none failed.
#include <builtin_interfaces/msg/Time.h>
#include <geometry_msgs/msg/PoseStamped.h>
#include <geometry_msgs/msg/WrenchStamped.h>
#include <visualization_msgs/msg/Marker.h>
#include <wire_msgs/msg/ArmState.h>
#include <wire_msgs/msg/GripperCommand.h>
#include <wire_msgs/msg/Health.h>
#include <wire_msgs/msg/MarkerSet.h>
#include <wire_msgs/msg/TaskRequest.h>
#include <wire_msgs/msg/TaskStatus.h>
#include <wire_msgs/msg/WireParams.h>
#include <wire_msgs/msg/WireShape.h>
#include <wire_msgs/msg/WireState.h>
#include <wire_msgs/msg/WireTruth.h>

#include <algorithm>
#include <cstdarg>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "cyclone_util.hpp"

namespace {
using namespace ftwire::interop;
using WireState = wire_msgs_msg_dds__WireState_;
using WireShape = wire_msgs_msg_dds__WireShape_;
using WireTruth = wire_msgs_msg_dds__WireTruth_;
using WireParams = wire_msgs_msg_dds__WireParams_;
using ArmState = wire_msgs_msg_dds__ArmState_;
using MarkerSet = wire_msgs_msg_dds__MarkerSet_;
using Health = wire_msgs_msg_dds__Health_;
using GripperCommand = wire_msgs_msg_dds__GripperCommand_;
using TaskRequest = wire_msgs_msg_dds__TaskRequest_;
using TaskStatus = wire_msgs_msg_dds__TaskStatus_;
using Wrench = geometry_msgs_msg_dds__WrenchStamped_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;
using Marker = visualization_msgs_msg_dds__Marker_;

struct Checks {
  int passed = 0;
  int failed = 0;
  [[gnu::format(printf, 4, 5)]] bool expect(bool ok, const char* name, const char* fmt, ...) {
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    std::printf("%s %s: %s\n", ok ? "PASS" : "FAIL", name, buf);
    std::fflush(stdout);
    (ok ? passed : failed)++;
    return ok;
  }
};

/// Per-topic tally of samples that broke an invariant, with the first reason.
struct Violations {
  std::map<std::string, long> count;
  std::map<std::string, std::string> first;
  void add(const std::string& topic, const std::string& why) {
    if (count[topic]++ == 0) first[topic] = why;
  }
};

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

bool unit(const Quat& q) { return std::abs(norm(q) - 1.0) < 1e-6; }

/// Checks a polyline of an inextensible wire of length L (known to a relative `l_tol`: an
/// estimate's L is the identified one) sampled at t_k = k·L/(m−1) from the base wire frame's
/// origin: m points, the first at the origin, every chord ≤ the arc L/(m−1) and ≥ 0.98 of it (a
/// chord falls short of its arc by ≈ (κ·Δs)²/24: under 2 % for κ·Δs < 0.69).
template <class Seq>
std::string polyline_error(const Seq& pts, double L, std::uint32_t m, double l_tol) {
  if (pts._length != m) return "points " + std::to_string(pts._length) + " != " + std::to_string(m);
  const auto& p0 = pts._buffer[0];
  if (std::abs(p0.x) + std::abs(p0.y) + std::abs(p0.z) > 1e-9) return "first point not at the origin";
  const double ds = L / (m - 1);
  for (std::uint32_t k = 1; k < m; ++k) {
    const auto& a = pts._buffer[k - 1];
    const auto& b = pts._buffer[k];
    const double d = distance({a.x, a.y, a.z}, {b.x, b.y, b.z});
    if (!(d <= ds * (1 + l_tol) && d >= 0.98 * ds * (1 - l_tol))) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "chord %u = %.6f m, arc %.6f m", k, d, ds);
      return buf;
    }
  }
  return "";
}

double stamp_s(const builtin_interfaces_msg_dds__Time_& t) { return t.sec + 1e-9 * t.nanosec; }

struct Args {
  int domain = 0;
  std::vector<std::string> services;
  std::vector<double> goal;
  double length = 0;
  std::uint32_t points = 0;
  std::vector<double> truth_c;
  std::map<std::string, double> rates;
  double timeout = 90;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "cyclone_ros2_peer: %s needs a value\n", k.c_str());
      std::exit(2);
    }
    const std::string v = argv[++i];
    if (k == "--domain") {
      a.domain = std::atoi(v.c_str());
    } else if (k == "--services") {
      std::size_t pos = 0;
      while (pos < v.size()) {
        const auto end = v.find(',', pos);
        a.services.push_back(v.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
        if (end == std::string::npos) break;
        pos = end + 1;
      }
    } else if (k == "--goal") {
      a.goal = numbers(v, 6, "--goal");
    } else if (k == "--length") {
      a.length = numbers(v, 1, "--length")[0];
    } else if (k == "--points") {
      a.points = static_cast<std::uint32_t>(numbers(v, 1, "--points")[0]);
    } else if (k == "--truth-c") {
      a.truth_c = numbers(v, 3, "--truth-c");
    } else if (k == "--rate") {
      const auto eq = v.find('=');
      if (eq == std::string::npos) {
        std::fprintf(stderr, "--rate: expected topic=hz, got '%s'\n", v.c_str());
        std::exit(2);
      }
      a.rates[v.substr(0, eq)] = numbers(v.substr(eq + 1), 1, "--rate")[0];
    } else if (k == "--timeout") {
      a.timeout = numbers(v, 1, "--timeout")[0];
    } else {
      std::fprintf(stderr, "cyclone_ros2_peer: unknown option %s\n", k.c_str());
      std::exit(2);
    }
  }
  if (a.goal.empty() || a.services.empty() || a.length <= 0 || a.points < 2 || a.truth_c.empty()) {
    std::fprintf(stderr,
                 "usage: cyclone_ros2_peer --domain N --services a,b --goal t1,..,f3 --length L "
                 "--points M --truth-c c1,c2,c3 [--rate topic=hz]\n");
    std::exit(2);
  }
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  Checks checks;
  Violations bad;
  const dds_entity_t pp =
      check(dds_create_participant(static_cast<dds_domainid_t>(args.domain), nullptr, nullptr),
            "create participant");

  // ------------------------------------------------------------ state the callbacks update
  std::map<std::string, std::deque<double>> arrivals;  // topic → arrival times (s)
  auto arrived = [&](const std::string& topic, double t) { arrivals[topic].push_back(t); };
  std::deque<std::array<double, 6>> recent_a;
  std::optional<std::uint64_t> last_seq;
  long valid_states = 0;
  long uncalibrated_states = 0;
  std::map<std::string, long> health_count;
  std::map<std::string, std::uint8_t> health_state;
  std::optional<WireParams> params;
  std::string params_method;
  std::optional<Pose> arm_b;
  std::uint64_t arm_last_command = 0;
  std::vector<std::uint64_t> commands;  // GripperCommand.request_id in arrival order
  std::vector<TaskStatus> statuses;
  std::vector<std::string> status_reasons;
  const std::uint64_t kRequestId = 7001;
  const char* kClient = "cyclone-ros2-peer";
  constexpr std::uint32_t kInvalid = wire_msgs_msg_dds__WireState_Constants_INVALID_MASK;

  Reader<WireState> wire(pp, &wire_msgs_msg_dds__WireState__desc, "rt/wire/ft", Role::kSensor,
                         [&](const WireState& m, double t) {
                           arrived("rt/wire/ft", t);
                           if (!finite(m.a, 6)) bad.add("rt/wire/ft", "non-finite a");
                           if (std::strcmp(m.header.frame_id, "base_wire") != 0)
                             bad.add("rt/wire/ft", std::string("frame_id ") + m.header.frame_id);
                           if (last_seq && m.seq <= *last_seq) bad.add("rt/wire/ft", "seq not increasing");
                           last_seq = m.seq;
                           if (stamp_s(m.raw_stamp) > stamp_s(m.header.stamp) + 1e-6)
                             bad.add("rt/wire/ft", "raw_stamp after the header stamp");
                           if ((m.flags & kInvalid) == 0) {
                             ++valid_states;
                             recent_a.push_back({m.a[0], m.a[1], m.a[2], m.a[3], m.a[4], m.a[5]});
                             if (recent_a.size() > 20) recent_a.pop_front();
                           }
                           if (m.flags & wire_msgs_msg_dds__WireState_Constants_FLAG_UNCALIBRATED)
                             ++uncalibrated_states;
                         });
  Reader<Wrench> raw(pp, &geometry_msgs_msg_dds__WrenchStamped__desc, "rt/wire/ft_raw", Role::kSensor,
                     [&](const Wrench& m, double t) {
                       arrived("rt/wire/ft_raw", t);
                       const double v[6] = {m.wrench.force.x,  m.wrench.force.y,  m.wrench.force.z,
                                            m.wrench.torque.x, m.wrench.torque.y, m.wrench.torque.z};
                       if (!finite(v, 6)) bad.add("rt/wire/ft_raw", "non-finite wrench");
                       if (std::strcmp(m.header.frame_id, "ft_sensor") != 0)
                         bad.add("rt/wire/ft_raw", std::string("frame_id ") + m.header.frame_id);
                     });
  Reader<MarkerSet> markers(pp, &wire_msgs_msg_dds__MarkerSet__desc, "rt/wire/markers", Role::kSensor,
                            [&](const MarkerSet& m, double t) {
                              arrived("rt/wire/markers", t);
                              if (m.markers._length == 0 || m.markers._length > 64)
                                bad.add("rt/wire/markers",
                                        "marker count " + std::to_string(m.markers._length));
                              for (std::uint32_t i = 0; i < m.markers._length; ++i) {
                                const auto& p = m.markers._buffer[i];
                                // On the wire: never farther from the base than its length.
                                if (!(distance({p.x, p.y, p.z}, {0, 0, 0}) <= args.length + 0.01))
                                  bad.add("rt/wire/markers", "marker beyond the wire's length");
                              }
                            });
  Reader<ArmState> arm(pp, &wire_msgs_msg_dds__ArmState__desc, "rt/wire/arm_state", Role::kSensor,
                       [&](const ArmState& m, double t) {
                         arrived("rt/wire/arm_state", t);
                         const Pose base = from_msg(m.base_world);
                         const Pose second = from_msg(m.second_world);
                         const Pose b = from_msg(m.b);
                         if (!unit(base.q) || !unit(second.q) || !unit(b.q))
                           bad.add("rt/wire/arm_state", "non-unit quaternion");
                         const Pose b2 = compose(inverse(base), second);
                         if (distance(b.p, b2.p) > 1e-6 || angle(b.q, b2.q) > 1e-6)
                           bad.add("rt/wire/arm_state", "b != base_world^-1 * second_world");
                         arm_b = b;
                         arm_last_command = m.last_command_id;
                       });
  Reader<WireShape> shape(pp, &wire_msgs_msg_dds__WireShape__desc, "rt/wire/shape", Role::kSensor,
                          [&](const WireShape& m, double t) {
                            arrived("rt/wire/shape", t);
                            const std::string e = polyline_error(m.points, args.length, args.points, 0.05);
                            if (!e.empty()) bad.add("rt/wire/shape", e);
                            if (e.empty()) {
                              const auto& tip = m.points._buffer[m.points._length - 1];
                              const Pose pb = from_msg(m.predicted_b);
                              if (distance({tip.x, tip.y, tip.z}, pb.p) > 1e-3)
                                bad.add("rt/wire/shape", "last point != predicted_b");
                            }
                            if (!finite(m.a, 6) || m.model == nullptr || m.model[0] == '\0')
                              bad.add("rt/wire/shape", "bad a or empty model");
                          });
  Reader<Marker> shape_marker(pp, &visualization_msgs_msg_dds__Marker__desc, "rt/wire/shape_marker",
                              Role::kSensor, [&](const Marker& m, double t) {
                                arrived("rt/wire/shape_marker", t);
                                if (m.type != visualization_msgs_msg_dds__Marker_Constants_LINE_STRIP ||
                                    m.points._length != args.points)
                                  bad.add("rt/wire/shape_marker", "not a LINE_STRIP of the shape's points");
                              });
  Reader<PoseStamped> residual(
      pp, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/wire/model_residual", Role::kSensor,
      [&](const PoseStamped& m, double t) {
        arrived("rt/wire/model_residual", t);
        if (!unit(from_msg(m.pose).q) || std::strcmp(m.header.frame_id, "second_wire") != 0)
          bad.add("rt/wire/model_residual", "non-unit quaternion or frame");
      });
  Reader<WireTruth> truth(pp, &wire_msgs_msg_dds__WireTruth__desc, "rt/wire/sim/truth", Role::kSensor,
                          [&](const WireTruth& m, double t) {
                            arrived("rt/wire/sim/truth", t);
                            const std::string e = polyline_error(m.points, args.length, args.points, 1e-6);
                            if (!e.empty()) bad.add("rt/wire/sim/truth", e);
                            for (int i = 0; i < 3; ++i)
                              if (std::abs(m.c[i] - args.truth_c[static_cast<std::size_t>(i)]) > 1e-9)
                                bad.add("rt/wire/sim/truth", "c differs from the configured wire");
                            if (std::abs(m.length - args.length) > 1e-9)
                              bad.add("rt/wire/sim/truth", "length");
                          });
  Reader<WireParams> params_reader(pp, &wire_msgs_msg_dds__WireParams__desc, "rt/wire/params", Role::kLatched,
                                   [&](const WireParams& m, double t) {
                                     arrived("rt/wire/params", t);
                                     params = m;
                                     params_method = m.method != nullptr ? m.method : "";
                                   });
  Reader<Health> health(pp, &wire_msgs_msg_dds__Health__desc, "rt/wire/health", Role::kHealth,
                        [&](const Health& m, double t) {
                          arrived("rt/wire/health", t);
                          const std::string s = m.service != nullptr ? m.service : "";
                          health_count[s]++;
                          health_state[s] = m.state;
                          if (m.pid == 0 || m.host == nullptr || m.host[0] == '\0')
                            bad.add("rt/wire/health", "no pid or host");
                        });
  Reader<GripperCommand> gripper(pp, &wire_msgs_msg_dds__GripperCommand__desc, "rt/wire/gripper_command",
                                 Role::kCommand, [&](const GripperCommand& m, double t) {
                                   arrived("rt/wire/gripper_command", t);
                                   if (!unit(from_msg(m.target).q))
                                     bad.add("rt/wire/gripper_command", "non-unit q");
                                   // Non-decreasing: ftwire-arm re-sends the executing command
                                   // (same id) for the simulator's watchdog (command_refresh).
                                   if (!commands.empty() && m.request_id < commands.back())
                                     bad.add("rt/wire/gripper_command", "request_id decreasing");
                                   commands.push_back(m.request_id);
                                 });
  Reader<TaskStatus> status(pp, &wire_msgs_msg_dds__TaskStatus__desc, "rt/wire/task/status", Role::kReliable,
                            [&](const TaskStatus& m, double t) {
                              arrived("rt/wire/task/status", t);
                              if (m.request_id != kRequestId) return;
                              statuses.push_back(m);
                              status_reasons.emplace_back(m.reason != nullptr ? m.reason : "");
                              statuses.back().client = nullptr;  // the loaned strings are not kept
                              statuses.back().reason = nullptr;
                              if (m.client == nullptr || std::strcmp(m.client, kClient) != 0)
                                bad.add("rt/wire/task/status", "client not echoed");
                            });
  auto poll_all = [&] {
    wire.poll();
    raw.poll();
    markers.poll();
    arm.poll();
    shape.poll();
    shape_marker.poll();
    residual.poll();
    truth.poll();
    params_reader.poll();
    health.poll();
    gripper.poll();
    status.poll();
  };
  auto spin = [&](double seconds, const std::function<bool()>& done = {}) {
    const double end = now_s() + seconds;
    while (now_s() < end) {
      poll_all();
      if (done && done()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return false;
  };

  // ------------------------------------------------------------ 1. discovery: every service's health
  const bool all_seen = spin(30, [&] {
    return std::all_of(args.services.begin(), args.services.end(),
                       [&](const std::string& s) { return health_count.count(s) > 0; });
  });
  std::string seen;
  for (const auto& [s, n] : health_count) seen += s + " ";
  checks.expect(all_seen, "discovery", "health of every service within 30 s (seen: %s)", seen.c_str());
  if (!all_seen) {
    std::printf("%d passed, %d failed\n", checks.passed, checks.failed);
    return 1;
  }

  // ------------------------------------------------------------ 2. rates over a 4 s window
  spin(1.0);
  for (auto& [t, q] : arrivals) q.clear();
  health_count.clear();
  const double window = 4.0;
  const double w0 = now_s();
  spin(window);
  for (const auto& [topic, hz] : args.rates) {
    const auto& q = arrivals[topic];
    const double rate =
        static_cast<double>(std::count_if(q.begin(), q.end(), [&](double t) { return t >= w0; })) / window;
    checks.expect(rate >= 0.7 * hz && rate <= 1.3 * hz, ("rate " + topic).c_str(),
                  "%.1f Hz (configured %.1f Hz)", rate, hz);
  }
  for (const auto& s : args.services) {
    const double rate = static_cast<double>(health_count[s]) / window;
    checks.expect(rate >= 0.5 && rate <= 1.5 &&
                      (health_state[s] == wire_msgs_msg_dds__Health_Constants_OK ||
                       health_state[s] == wire_msgs_msg_dds__Health_Constants_DEGRADED),
                  ("health " + s).c_str(), "%.2f Hz, state %u", rate, health_state[s]);
  }

  // ------------------------------------------------------------ 3. latched params (late joiner)
  checks.expect(params.has_value() && params->length > 0.5 * args.length &&
                    params->length < 1.5 * args.length && params->c[0] > 0 && params->c[1] > 0 &&
                    params->c[2] > 0,
                "latched rt/wire/params", "received on joining: c = (%.4f, %.4f, %.4f) N m^2, L = %.4f m, %s",
                params ? params->c[0] : NAN, params ? params->c[1] : NAN, params ? params->c[2] : NAN,
                params ? params->length : NAN, params_method.c_str());
  const long uncal_before = uncalibrated_states;
  checks.expect(wire.count() > 0 && valid_states >= 0.95 * static_cast<double>(wire.count()), "flags",
                "%ld of %ld WireStates valid by INVALID_MASK (%ld carry the advisory FLAG_UNCALIBRATED)",
                valid_states, wire.count(), uncal_before);

  // ------------------------------------------------------------ 4. a command from Cyclone
  const dds_entity_t request_topic = topic(pp, &wire_msgs_msg_dds__TaskRequest__desc, "rt/wire/task/request");
  {
    // DDS default QoS offers no deadline; ftwire-arm's reader requests 1 s: the two must not match.
    dds_qos_t* q = qos(Role::kReliable);
    const dds_entity_t w = check(dds_create_writer(pp, request_topic, q, nullptr), "writer without deadline");
    dds_delete_qos(q);
    dds_offered_incompatible_qos_status_t st{};
    const bool refused = spin(10, [&] {
      dds_get_offered_incompatible_qos_status(w, &st);
      return st.total_count > 0;
    });
    checks.expect(refused && st.last_policy_id == DDS_DEADLINE_QOS_POLICY_ID, "command QoS",
                  "a TaskRequest writer without a deadline is refused for DEADLINE (policy %u, %u time(s))",
                  st.last_policy_id, st.total_count);
    dds_delete(w);
  }
  const dds_entity_t request_writer = writer(pp, request_topic, Role::kCommand);
  dds_publication_matched_status_t pm{};
  dds_subscription_matched_status_t sm{};
  const bool matched = spin(10, [&] {
    dds_get_publication_matched_status(request_writer, &pm);
    dds_get_subscription_matched_status(status.entity(), &sm);
    return pm.current_count > 0 && sm.current_count > 0;
  });
  checks.expect(matched, "command matched",
                "TaskRequest writer matched %u reader(s), TaskStatus reader %u writer(s)", pm.current_count,
                sm.current_count);
  std::array<double, 6> a_start{};
  for (const auto& a : recent_a)
    for (int i = 0; i < 6; ++i)
      a_start[static_cast<std::size_t>(i)] += a[static_cast<std::size_t>(i)] / recent_a.size();
  const std::optional<Pose> b_start = arm_b;
  const std::size_t commands_before = commands.size();

  TaskRequest req{};
  wall_stamp(&req.header.stamp.sec, &req.header.stamp.nanosec);
  req.header.frame_id = const_cast<char*>("base_wire");
  req.request_id = kRequestId;
  req.client = const_cast<char*>(kClient);
  req.kind = wire_msgs_msg_dds__TaskRequest_Constants_GOTO;
  for (int i = 0; i < 6; ++i) req.goal_wrench[i] = args.goal[static_cast<std::size_t>(i)];
  check(dds_write(request_writer, &req), "write TaskRequest");
  const double t_sent = now_s();
  auto terminal = [&] {
    return !statuses.empty() && statuses.back().state >= wire_msgs_msg_dds__TaskStatus_Constants_SUCCEEDED;
  };
  const bool ended = spin(args.timeout, terminal);
  const double t_end = now_s();
  std::string states;
  for (const auto& s : statuses) states += std::to_string(s.state) + " ";
  checks.expect(ended, "task ended", "terminal TaskStatus after %.1f s (states: %s)", t_end - t_sent,
                states.c_str());
  checks.expect(
      !statuses.empty() && statuses.front().state == wire_msgs_msg_dds__TaskStatus_Constants_ACCEPTED,
      "task accepted", "first status of request %llu is ACCEPTED",
      static_cast<unsigned long long>(kRequestId));
  const bool running = std::any_of(statuses.begin(), statuses.end(), [](const TaskStatus& s) {
    return s.state == wire_msgs_msg_dds__TaskStatus_Constants_RUNNING;
  });
  checks.expect(running, "task running", "RUNNING statuses seen");
  const bool succeeded = ended && statuses.back().state == wire_msgs_msg_dds__TaskStatus_Constants_SUCCEEDED;
  checks.expect(succeeded, "task succeeded", "last state %u after %u steps, error %.4f: %s",
                statuses.empty() ? 255U : statuses.back().state, statuses.empty() ? 0U : statuses.back().step,
                statuses.empty() ? NAN : statuses.back().error,
                status_reasons.empty() ? "" : status_reasons.back().c_str());
  spin(1.0);  // the arm's last ArmState after the last command
  const std::size_t sent = commands.size() - commands_before;
  checks.expect(sent > 0 && arm_last_command == commands.back(), "arm executed",
                "%zu GripperCommand(s) seen, ArmState.last_command_id %llu == last command %llu", sent,
                static_cast<unsigned long long>(arm_last_command),
                static_cast<unsigned long long>(commands.empty() ? 0 : commands.back()));
  const double moved = (b_start && arm_b) ? distance(b_start->p, arm_b->p) : 0.0;
  checks.expect(moved > 1e-3, "arm moved", "b moved by %.1f mm", moved * 1e3);
  // The measured wrench came to the goal: in the normalised metric of the latched parameters
  // (torque·L/c2, force·L²/c2), much closer than where it started.
  std::array<double, 6> a_end{};
  for (const auto& a : recent_a)
    for (int i = 0; i < 6; ++i)
      a_end[static_cast<std::size_t>(i)] += a[static_cast<std::size_t>(i)] / recent_a.size();
  const double L = params ? params->length : args.length;
  const double c2 = params ? params->c[1] : args.truth_c[1];
  auto dist = [&](const std::array<double, 6>& a) {
    double s = 0;
    for (int i = 0; i < 6; ++i) {
      const double scale = i < 3 ? L / c2 : L * L / c2;
      const double d = (a[static_cast<std::size_t>(i)] - args.goal[static_cast<std::size_t>(i)]) * scale;
      s += d * d;
    }
    return std::sqrt(s);
  };
  const double d0 = dist(a_start);
  const double d1 = dist(a_end);
  // The goto ends once ftwire-arm's own error is below its tolerance (2 × the feedback
  // resolution, 0.18–0.20 here); this average of the last wrenches adds noise of the same order,
  // so the bound is a fraction of the start distance, not the tolerance itself (seen: 0.2009).
  checks.expect(d1 < 0.07 * d0, "goal reached", "measured distance to the goal %.4f -> %.4f (normalised)", d0,
                d1);

  const char* topics[] = {
      "rt/wire/ft",     "rt/wire/ft_raw",       "rt/wire/markers",         "rt/wire/arm_state",
      "rt/wire/shape",  "rt/wire/shape_marker", "rt/wire/model_residual",  "rt/wire/sim/truth",
      "rt/wire/params", "rt/wire/health",       "rt/wire/gripper_command", "rt/wire/task/status"};
  std::map<std::string, long> totals{{"rt/wire/ft", wire.count()},
                                     {"rt/wire/ft_raw", raw.count()},
                                     {"rt/wire/markers", markers.count()},
                                     {"rt/wire/arm_state", arm.count()},
                                     {"rt/wire/shape", shape.count()},
                                     {"rt/wire/shape_marker", shape_marker.count()},
                                     {"rt/wire/model_residual", residual.count()},
                                     {"rt/wire/sim/truth", truth.count()},
                                     {"rt/wire/params", params_reader.count()},
                                     {"rt/wire/health", health.count()},
                                     {"rt/wire/gripper_command", gripper.count()},
                                     {"rt/wire/task/status", status.count()}};
  for (const char* t : topics) {
    const long n = totals[t];
    const long v = bad.count[t];
    checks.expect(n > 0 && v == 0, ("decoded " + std::string(t)).c_str(),
                  "%ld samples, %ld broke an invariant%s%s", n, v, v ? ": " : "",
                  v ? bad.first[t].c_str() : "");
  }
  std::printf("%d passed, %d failed\n", checks.passed, checks.failed);
  dds_delete(pp);
  return checks.failed == 0 ? 0 : 1;
}
