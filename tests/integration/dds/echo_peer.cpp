/// Test peer for the cross-process round trip: for every message type it subscribes
/// "ftwire_test/in/<Type>" and republishes each sample unchanged on "ftwire_test/out/<Type>".
/// Usage: ftwire_echo_peer <domain_id> <timeout_s>. Exits 0 on SIGTERM or after the timeout.
#include <signal.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <thread>

#include "ftwire/dds/publisher.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "message_fill.hpp"

namespace {
volatile sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

template <class PST>
struct Echo {
  std::unique_ptr<ftwire::dds::Publisher<PST>> out;
  std::unique_ptr<ftwire::dds::Subscriber<PST>> in;
  Echo(const std::shared_ptr<ftwire::dds::Participant>& p, const std::string& name) {
    out = std::make_unique<ftwire::dds::Publisher<PST>>(p, "ftwire_test/out/" + name,
                                                        ftwire::dds::Role::kReliable);
    auto* o = out.get();
    in = std::make_unique<ftwire::dds::Subscriber<PST>>(
        p, "ftwire_test/in/" + name, ftwire::dds::Role::kReliable,
        [o](const typename PST::type& m, const ftwire::dds::SampleMeta&) { o->publish(m); });
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: ftwire_echo_peer <domain_id> <timeout_s>\n";
    return 2;
  }
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  ftwire::dds::ParticipantConfig pc;
  pc.domain_id = std::atoi(argv[1]);
  pc.name = "ftwire-echo-peer";
  std::string error;
  auto participant = ftwire::dds::Participant::create(pc, &error);
  if (!participant) {
    std::cerr << error << "\n";
    return 3;
  }
  {
    auto echoes = std::apply(
        [&](auto... tags) {
          return std::make_tuple(
              std::make_shared<Echo<typename decltype(tags)::type>>(participant, tags.name)...);
        },
        ftwire::test::all_message_types());
    std::cout << "ready" << std::endl;
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(std::atoi(argv[2]));
    while (g_stop == 0 && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  return 0;
}
