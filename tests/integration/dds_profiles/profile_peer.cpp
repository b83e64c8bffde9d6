/// Test peer of dds_profiles_test: a plain ftwire participant (its transports come only from the
/// Fast DDS profiles, FASTRTPS_DEFAULT_PROFILES_FILE or argv[3]) that plays the simulator for
/// ftwire-sensing. It publishes a raw wrench with a fresh stamp every 20 ms and prints
/// "roundtrip <stamp>" once a WireState comes back whose raw_stamp is one of its own stamps, i.e.
/// a sample went from this process to ftwire-sensing and another one back.
/// Usage: ftwire_profile_peer <domain_id> <timeout_s> [profiles_file]. Exits 0 on SIGTERM or
/// after the timeout, 3 if the participant cannot be created.
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <signal.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <set>
#include <thread>

#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"

namespace {
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: ftwire_profile_peer <domain_id> <timeout_s> [profiles_file]\n";
    return 2;
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  ftwire::dds::ParticipantConfig pc;
  pc.domain_id = std::atoi(argv[1]);
  pc.name = "ftwire-profile-peer";
  if (argc == 4) pc.profiles_file = argv[3];
  std::string error;
  auto participant = ftwire::dds::Participant::create(pc, &error);
  if (!participant) {
    std::cerr << "ftwire_profile_peer: " << error << "\n";
    return 3;
  }
  std::mutex mutex;
  std::set<std::int64_t> sent;
  std::atomic<bool> reported{false};
  {
    ftwire::dds::Publisher<geometry_msgs::msg::WrenchStampedPubSubType> raw(
        participant, ftwire::dds::topics::kRawWrench, ftwire::dds::Role::kSensorStream);
    ftwire::dds::Subscriber<wire_msgs::msg::WireStatePubSubType> states(
        participant, ftwire::dds::topics::kWireState, ftwire::dds::Role::kSensorStream,
        [&](const wire_msgs::msg::WireState& s, const ftwire::dds::SampleMeta&) {
          const std::int64_t stamp = ftwire::dds::from_msg_time(s.raw_stamp());
          std::lock_guard lock(mutex);
          if (sent.count(stamp) != 0 && !reported.exchange(true)) {
            std::cout << "roundtrip " << stamp << std::endl;
          }
        });
    std::cout << "ready" << std::endl;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::atoi(argv[2]));
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
      geometry_msgs::msg::WrenchStamped m;
      const std::int64_t stamp = ftwire::dds::now_ns();
      {
        std::lock_guard lock(mutex);
        sent.insert(stamp);
      }
      m.header().stamp(ftwire::dds::to_msg_time(stamp));
      m.header().frame_id("ft_sensor");
      raw.publish(m);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return 0;
}
