/// Test peer of security_test: a participant with whatever credentials the test gives it (none,
/// a foreign CA's identity, a valid identity with its own or forged permissions) that tries to
/// take part in a secured ftwire system.
///
///   listen   reads rt/wire/ft (WireState) and rt/wire/health and counts what it discovers;
///   command  also tries to command the robot: a writer of rt/wire/task/request (a GOTO every
///            50 ms) and one of rt/wire/gripper_command (a gripper target every 50 ms, request ids
///            from 7000000 on), each reported "ok" or "denied" when the participant's own access
///            control refuses to create it.
///
/// Prints "ready" once its participant exists and, at the end, one line
///   summary participants=P authorized=A unauthorized=U writers=W readers=R ft=N health=H
///           task_writer=ok|denied|- gripper_writer=ok|denied|- task_matched=M gripper_matched=M
///           published=K
/// (writers/readers: remote ftwire endpoints discovered, topics rt/wire/…; authorized /
/// unauthorized: remote participants whose authentication succeeded / failed).
/// Usage: ftwire_security_peer listen|command <domain> <seconds> [--secure DIR --identity ID]
///        [--identity-ca F] [--cert F] [--key F] [--permissions-ca F] [--governance F]
///        [--permissions F]. Exit 0 after the time or on SIGTERM, 3 if the participant cannot be
/// created (the reason on stderr), 2 on bad usage.
#include <signal.h>
#include <wire_msgs/msg/GripperCommandPubSubTypes.h>
#include <wire_msgs/msg/HealthPubSubTypes.h>
#include <wire_msgs/msg/TaskRequestPubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"

namespace {
namespace fd = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

bool ftwire_topic(const std::string& name) { return name.rfind("rt/wire/", 0) == 0; }

/// Counts what discovery and authentication report about remote participants and endpoints.
class Watcher : public fd::DomainParticipantListener {
 public:
  void on_participant_discovery(fd::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) ++participants;
  }
  void onParticipantAuthentication(fd::DomainParticipant*,
                                   rtps::ParticipantAuthenticationInfo&& info) override {
    if (info.status == rtps::ParticipantAuthenticationInfo::AUTHORIZED_PARTICIPANT)
      ++authorized;
    else
      ++unauthorized;
  }
  void on_publisher_discovery(fd::DomainParticipant* p, rtps::WriterDiscoveryInfo&& info) override {
    // Fast DDS reports this participant's own endpoints too: only remote ones count.
    if (info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER &&
        info.info.guid().guidPrefix != p->guid().guidPrefix &&
        ftwire_topic(info.info.topicName().to_string()))
      ++writers;
  }
  void on_subscriber_discovery(fd::DomainParticipant* p, rtps::ReaderDiscoveryInfo&& info) override {
    if (info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER &&
        info.info.guid().guidPrefix != p->guid().guidPrefix &&
        ftwire_topic(info.info.topicName().to_string()))
      ++readers;
  }
  std::atomic<int> participants{0}, authorized{0}, unauthorized{0}, writers{0}, readers{0};
};

/// A writer, or nothing when the participant's access control refuses it.
template <class PST>
std::unique_ptr<ftwire::dds::Publisher<PST>> try_writer(const std::shared_ptr<ftwire::dds::Participant>& p,
                                                        std::string_view topic, std::string* state) {
  try {
    auto w = std::make_unique<ftwire::dds::Publisher<PST>>(p, topic, ftwire::dds::Role::kCommand);
    *state = "ok";
    return w;
  } catch (const std::exception& e) {
    std::cerr << "denied: " << e.what() << "\n";
    *state = "denied";
    return nullptr;
  }
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ftwire security test peer"};
  std::string mode;
  int domain = 0;
  double seconds = 5.0;
  std::string dir, identity;
  ftwire::dds::SecurityConfig s;
  app.add_option("mode", mode)->required()->check(CLI::IsMember({"listen", "command"}));
  app.add_option("domain", domain)->required();
  app.add_option("seconds", seconds)->required();
  app.add_option("--secure", dir);
  app.add_option("--identity", identity);
  app.add_option("--identity-ca", s.identity_ca);
  app.add_option("--cert", s.identity_certificate);
  app.add_option("--key", s.private_key);
  app.add_option("--permissions-ca", s.permissions_ca);
  app.add_option("--governance", s.governance);
  app.add_option("--permissions", s.permissions);
  CLI11_PARSE(app, argc, argv);
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);

  ftwire::dds::ParticipantConfig pc;
  pc.domain_id = domain;
  pc.name = "ftwire-security-peer";
  if (!dir.empty()) {
    // The folder's files of `identity`, each one replaced by an explicit flag.
    auto d = ftwire::dds::security_from_dir(dir, identity);
    for (auto [field, given] : {std::pair{&d.identity_ca, &s.identity_ca},
                                {&d.identity_certificate, &s.identity_certificate},
                                {&d.private_key, &s.private_key},
                                {&d.permissions_ca, &s.permissions_ca},
                                {&d.governance, &s.governance},
                                {&d.permissions, &s.permissions}}) {
      if (!given->empty()) *field = *given;
    }
    pc.security = d;
  }
  std::string error;
  auto participant = ftwire::dds::Participant::create(pc, &error);
  if (!participant) {
    std::cerr << "ftwire_security_peer: " << error << "\n";
    return 3;
  }
  Watcher watcher;
  // No status of the mask: a participant listener with data_on_readers would take the samples
  // away from the readers' own listeners (discovery and authentication are reported regardless).
  participant->native()->set_listener(&watcher, fd::StatusMask::none());
  std::cout << "ready" << std::endl;
  std::string task_state = "-", gripper_state = "-";
  int published = 0, task_matched = 0, gripper_matched = 0;
  std::uint64_t ft = 0, health = 0;
  {
    ftwire::dds::Subscriber<wire_msgs::msg::WireStatePubSubType> states(
        participant, ftwire::dds::topics::kWireState, ftwire::dds::Role::kSensorStream);
    ftwire::dds::Subscriber<wire_msgs::msg::HealthPubSubType> healths(
        participant, ftwire::dds::topics::kHealth, ftwire::dds::Role::kHealth);
    std::unique_ptr<ftwire::dds::Publisher<wire_msgs::msg::TaskRequestPubSubType>> tasks;
    std::unique_ptr<ftwire::dds::Publisher<wire_msgs::msg::GripperCommandPubSubType>> grippers;
    if (mode == "command") {
      tasks = try_writer<wire_msgs::msg::TaskRequestPubSubType>(
          participant, ftwire::dds::topics::kTaskRequest, &task_state);
      grippers = try_writer<wire_msgs::msg::GripperCommandPubSubType>(
          participant, ftwire::dds::topics::kGripperCommand, &gripper_state);
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
      if (tasks) {
        wire_msgs::msg::TaskRequest r;
        r.request_id(static_cast<std::uint64_t>(published + 1));
        r.client("ftwire-security-peer");
        r.kind(wire_msgs::msg::TaskRequest_Constants::GOTO);
        r.goal_wrench({0.01, -0.2, 2.3, -15.0, -0.2, -0.1});
        tasks->publish(r);
        task_matched = std::max(task_matched, tasks->matched());
      }
      if (grippers) {
        wire_msgs::msg::GripperCommand c;
        c.header().stamp(ftwire::dds::to_msg_time(ftwire::dds::now_ns()));
        c.header().frame_id("base_wire");
        c.request_id(7000000 + static_cast<std::uint64_t>(published));
        c.target().position().x(0.05);  // 5 cm from the base gripper, identity rotation
        c.target().orientation().w(1.0);
        grippers->publish(c);
        gripper_matched = std::max(gripper_matched, grippers->matched());
      }
      if (tasks || grippers) ++published;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ft = states.received();
    health = healths.received();
  }
  participant->native()->set_listener(nullptr);
  std::cout << "summary participants=" << watcher.participants << " authorized=" << watcher.authorized
            << " unauthorized=" << watcher.unauthorized << " writers=" << watcher.writers
            << " readers=" << watcher.readers << " ft=" << ft << " health=" << health
            << " task_writer=" << task_state << " gripper_writer=" << gripper_state
            << " task_matched=" << task_matched << " gripper_matched=" << gripper_matched
            << " published=" << published << std::endl;
  return 0;
}
