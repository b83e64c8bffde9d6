/// A stand-in for a real robot's ROS 2 stack, written with Cyclone DDS only: a Cartesian pose
/// controller that takes the second gripper's target as geometry_msgs/PoseStamped (world frame,
/// tool pose) and publishes both grippers' measured tool poses as geometry_msgs/PoseStamped. Its
/// "hardware" is ftwire-sim's arm: the setpoint moves towards the target at most max_linear ·
/// dt and max_angular · dt per cycle and goes to the simulator as GripperCommand; the simulator's
/// ArmState is what it measures. So ftwire-arm (pose_stamped driver, Fast DDS) closes its loop
/// through this process.
///
/// usage: cyclone_pose_arm --domain N [--target-topic T] [--base-topic T] [--second-topic T]
///          [--max-linear m/s] [--max-angular rad/s] [--rate hz] [--base-wire-in-tool x,y,z,qw,qx,qy,qz]
///          [--second-wire-in-tool …] [--mute-after-targets n] [--duration s]
/// --mute-after-targets n: stop publishing measured poses after the n-th target (a dead robot
/// driver: ftwire-arm must stop the task); SIGUSR1 does the same from then on. Targets that differ
/// from the previous one and arrive later than --mute-grace s (default 0.5) after muting are
/// counted: ftwire-arm must compute no new target from stale measured poses. Prints a summary line at the
/// end (SIGTERM/SIGINT or
/// --duration; flushed, the test parses it); exit 0. The summary also gives the targets' arrival
/// rate and largest gap, how far the second gripper moved, and how many GripperCommands came
/// from another writer than this process's (ftwire-arm on the pose driver must send none).
#include <geometry_msgs/msg/PoseStamped.h>
#include <signal.h>
#include <wire_msgs/msg/ArmState.h>
#include <wire_msgs/msg/GripperCommand.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <optional>
#include <thread>

#include "cyclone_util.hpp"

namespace {
using namespace ftwire::interop;
using ArmState = wire_msgs_msg_dds__ArmState_;
using GripperCommand = wire_msgs_msg_dds__GripperCommand_;
using PoseStamped = geometry_msgs_msg_dds__PoseStamped_;

std::atomic<bool> g_quit{false};
std::atomic<bool> g_mute{false};
void on_signal(int /*sig*/) { g_quit = true; }
void on_mute(int /*sig*/) { g_mute = true; }

Pose offset(const std::string& s) {
  const auto v = numbers(s, 7, "wire-in-tool offset");
  return {{v[0], v[1], v[2]}, {v[3], v[4], v[5], v[6]}};
}

}  // namespace

int main(int argc, char** argv) {
  int domain = 0;
  std::string target_topic = "rt/arm/second/target_pose";
  std::string base_topic = "rt/arm/base/pose";
  std::string second_topic = "rt/arm/second/pose";
  double max_linear = 0.1;
  double max_angular = 0.5;
  double rate = 50;
  double duration = 600;
  long mute_after = -1;
  double mute_grace = 0.5;
  Pose base_off;
  Pose second_off;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const std::string v = argv[i + 1];
    if (k == "--domain") {
      domain = std::atoi(v.c_str());
    } else if (k == "--target-topic") {
      target_topic = v;
    } else if (k == "--base-topic") {
      base_topic = v;
    } else if (k == "--second-topic") {
      second_topic = v;
    } else if (k == "--max-linear") {
      max_linear = numbers(v, 1, k.c_str())[0];
    } else if (k == "--max-angular") {
      max_angular = numbers(v, 1, k.c_str())[0];
    } else if (k == "--rate") {
      rate = numbers(v, 1, k.c_str())[0];
    } else if (k == "--duration") {
      duration = numbers(v, 1, k.c_str())[0];
    } else if (k == "--mute-grace") {
      mute_grace = numbers(v, 1, k.c_str())[0];
    } else if (k == "--mute-after-targets") {
      mute_after = static_cast<long>(numbers(v, 1, k.c_str())[0]);
    } else if (k == "--base-wire-in-tool") {
      base_off = offset(v);
    } else if (k == "--second-wire-in-tool") {
      second_off = offset(v);
    } else {
      std::fprintf(stderr, "cyclone_pose_arm: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  if (!(rate > 0 && max_linear > 0 && max_angular > 0)) {
    std::fprintf(stderr, "cyclone_pose_arm: --rate, --max-linear, --max-angular must be > 0\n");
    return 2;
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  signal(SIGUSR1, on_mute);

  const dds_entity_t pp = check(dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr),
                                "create participant");
  const dds_entity_t pose_topic_base =
      topic(pp, &geometry_msgs_msg_dds__PoseStamped__desc, base_topic.c_str());
  const dds_entity_t pose_topic_second =
      topic(pp, &geometry_msgs_msg_dds__PoseStamped__desc, second_topic.c_str());
  const dds_entity_t base_writer = writer(pp, pose_topic_base, Role::kSensor);
  const dds_entity_t second_writer = writer(pp, pose_topic_second, Role::kSensor);
  const dds_entity_t command_writer = writer(
      pp, topic(pp, &wire_msgs_msg_dds__GripperCommand__desc, "rt/wire/gripper_command"), Role::kCommand);

  std::optional<Pose> base_wire;    // measured (simulator): base wire frame in the world
  std::optional<Pose> second_wire;  // second wire frame in the world
  std::optional<Pose> target_wire;  // commanded by ftwire-arm, as the second wire frame
  std::optional<Pose> setpoint;     // integrated towards target_wire
  long targets = 0;
  long poses_published = 0;
  long commands = 0;
  long frame_errors = 0;
  std::uint64_t request_id = 1;
  double first_target_s = 0;  // arrival times (steady clock, s)
  double last_target_s = 0;
  double max_gap_s = 0;
  std::optional<Pose> start_wire;  // the second wire frame when first measured
  double moved_m = 0;              // largest distance of the second wire frame from start_wire
  double muted_since_s = -1;       // when the pose stream went silent (steady clock, s)
  long new_targets_muted = 0;      // targets different from the previous one, mute_grace after that
  auto muted = [&] { return g_mute || (mute_after >= 0 && targets >= mute_after); };

  auto publish_measured = [&](const ArmState& m) {
    base_wire = from_msg(m.base_world);
    second_wire = from_msg(m.second_world);
    if (!start_wire) start_wire = second_wire;
    moved_m = std::max(moved_m, distance(start_wire->p, second_wire->p));
    if (muted()) return;  // a dead robot driver
    PoseStamped ps{};
    wall_stamp(&ps.header.stamp.sec, &ps.header.stamp.nanosec);
    ps.header.frame_id = const_cast<char*>("world");
    to_msg(compose(*base_wire, inverse(base_off)), &ps.pose);
    dds_write(base_writer, &ps);
    to_msg(compose(*second_wire, inverse(second_off)), &ps.pose);
    dds_write(second_writer, &ps);
    ++poses_published;
  };
  Reader<ArmState> arm(pp, &wire_msgs_msg_dds__ArmState__desc, "rt/wire/arm_state", Role::kSensor,
                       [&](const ArmState& m, double) { publish_measured(m); });
  // A ROS 2 controller's command subscription: reliable, keep last 1.
  Reader<PoseStamped> target(
      pp, &geometry_msgs_msg_dds__PoseStamped__desc, target_topic.c_str(), Role::kCommand,
      [&](const PoseStamped& m, double) {
        if (std::strcmp(m.header.frame_id, "world") != 0) {
          ++frame_errors;
          return;
        }
        const Pose next_target = compose(from_msg(m.pose), second_off);
        const double t = now_s();
        if (muted_since_s >= 0 && t > muted_since_s + mute_grace && target_wire &&
            (distance(next_target.p, target_wire->p) > 1e-9 || angle(next_target.q, target_wire->q) > 1e-9))
          ++new_targets_muted;
        target_wire = next_target;
        if (targets == 0) first_target_s = t;
        if (targets > 0) max_gap_s = std::max(max_gap_s, t - last_target_s);
        last_target_s = t;
        ++targets;
      });
  // Every GripperCommand on the simulator's topic, this process's own included (local delivery):
  // one from any other writer means something else than this stand-in drove the arm.
  dds_instance_handle_t own_handle = 0;
  check(dds_get_instance_handle(command_writer, &own_handle), "writer instance handle");
  long own_seen = 0;
  long foreign_commands = 0;
  Reader<GripperCommand>* commands_reader = nullptr;
  Reader<GripperCommand> command_echo(pp, &wire_msgs_msg_dds__GripperCommand__desc, "rt/wire/gripper_command",
                                      Role::kReliable, [&](const GripperCommand& /*c*/, double) {
                                        const dds_sample_info_t* info = commands_reader->info();
                                        if (info != nullptr && info->publication_handle == own_handle) {
                                          ++own_seen;
                                        } else {
                                          ++foreign_commands;
                                        }
                                      });
  commands_reader = &command_echo;

  const double dt = 1.0 / rate;
  const double t_end = now_s() + duration;
  double next = now_s();
  while (!g_quit && now_s() < t_end) {
    arm.poll();
    target.poll();
    command_echo.poll();
    if (muted_since_s < 0 && muted()) muted_since_s = now_s();
    if (now_s() >= next) {
      next += dt;
      if (!setpoint && second_wire) setpoint = second_wire;
      if (setpoint && target_wire && base_wire) {
        // Rate limit: at most max_linear·dt and max_angular·dt towards the target per cycle.
        const double dp = distance(setpoint->p, target_wire->p);
        const double da = angle(setpoint->q, target_wire->q);
        const double s =
            std::min({1.0, dp > 0 ? max_linear * dt / dp : 1.0, da > 0 ? max_angular * dt / da : 1.0});
        if (dp > 1e-9 || da > 1e-9) {
          Pose next_sp;
          for (int i = 0; i < 3; ++i)
            next_sp.p[static_cast<std::size_t>(i)] =
                setpoint->p[static_cast<std::size_t>(i)] +
                s * (target_wire->p[static_cast<std::size_t>(i)] - setpoint->p[static_cast<std::size_t>(i)]);
          next_sp.q = s >= 1.0 ? target_wire->q : slerp(setpoint->q, target_wire->q, s);
          setpoint = next_sp;
          GripperCommand c{};
          wall_stamp(&c.header.stamp.sec, &c.header.stamp.nanosec);
          c.header.frame_id = const_cast<char*>("base_wire");
          c.request_id = request_id++;
          to_msg(compose(inverse(*base_wire), *setpoint), &c.target);
          dds_write(command_writer, &c);
          ++commands;
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  command_echo.poll();
  const double span = last_target_s - first_target_s;
  std::printf(
      "cyclone_pose_arm: %ld targets received, %ld GripperCommands sent, %ld pose pairs published, "
      "%ld targets in a wrong frame; targets over %.2f s at %.1f Hz, largest gap %.3f s; second gripper "
      "moved %.1f mm; GripperCommands seen: %ld own, %ld foreign; %ld new targets while muted\n",
      targets, commands, poses_published, frame_errors, span,
      targets > 1 && span > 0 ? (targets - 1) / span : 0.0, max_gap_s, moved_m * 1e3, own_seen,
      foreign_commands, new_targets_muted);
  std::fflush(stdout);
  dds_delete(pp);
  return 0;
}
