/// `ftwire status`: listens to the health topic of a domain and prints every service's health.
#include <wire_msgs/msg/HealthPubSubTypes.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "command_registry.hpp"
#include "dds_options.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"

namespace ftwire::cli {
namespace {

const char* state_name(uint8_t s) {
  switch (s) {
    case 0:
      return "starting";
    case 1:
      return "ok";
    case 2:
      return "degraded";
    case 3:
      return "error";
    case 4:
      return "stopping";
    default:
      return "?";
  }
}

struct StatusOptions {
  DdsOptions dds;
  double wait_s = 2.5;
  bool json = false;
};

int run_status(const StatusOptions& o) {
  auto participant = o.dds.make_participant("ftwire-status");
  dds::Subscriber<wire_msgs::msg::HealthPubSubType> health(participant, dds::topics::kHealth,
                                                           dds::Role::kHealth);
  std::this_thread::sleep_for(std::chrono::duration<double>(o.wait_s));
  std::map<std::string, wire_msgs::msg::Health> latest;  // key: service@host:pid
  for (auto& h : health.take_all()) {
    latest[h.service() + "@" + h.host() + ":" + std::to_string(h.pid())] = h;
  }
  if (o.json) {
    // Keys in this order (ordered_json): docker/healthcheck.sh matches the service, host, pid and
    // state prefix of each object.
    auto all = nlohmann::ordered_json::array();
    for (const auto& [key, h] : latest) {
      all.push_back({{"service", h.service()},
                     {"host", h.host()},
                     {"pid", h.pid()},
                     {"state", state_name(h.state())},
                     {"rate_in", h.rate_in()},
                     {"rate_out", h.rate_out()},
                     {"rss_mib", h.rss_mib()},
                     {"cpu_percent", h.cpu_percent()},
                     {"uptime", h.uptime()},
                     {"last_error", h.last_error()},
                     {"peers", h.peers()},
                     {"peers_unauthenticated", h.peers_unauthenticated()}});
    }
    // Names and errors come from the network: replaced, not trusted, when not UTF-8.
    std::printf("%s\n", all.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  } else if (latest.empty()) {
    std::printf("no ftwire services seen on DDS domain %d within %.1f s\n", o.dds.domain, o.wait_s);
  } else {
    std::printf("%-18s %-14s %7s %-9s %9s %9s %8s %6s %8s %5s  %s\n", "SERVICE", "HOST", "PID", "STATE",
                "IN/s", "OUT/s", "RSS MiB", "CPU%", "UPTIME", "PEERS", "LAST ERROR");
    for (const auto& [key, h] : latest) {
      std::printf("%-18s %-14s %7u %-9s %9.1f %9.1f %8.1f %6.1f %7.0fs %5u  %s\n", h.service().c_str(),
                  h.host().c_str(), h.pid(), state_name(h.state()), h.rate_in(), h.rate_out(), h.rss_mib(),
                  h.cpu_percent(), h.uptime(), h.peers(), h.last_error().c_str());
    }
  }
  return latest.empty() ? 1 : 0;
}

FTWIRE_COMMAND("status", [](CLI::App& app) -> std::function<int()> {
  app.description("Discover ftwire services on a DDS domain and print their health (exit 1 if none)");
  auto o = std::make_shared<StatusOptions>();
  o->dds.add_to(app);
  app.add_option("--wait", o->wait_s, "seconds to listen for health reports")->check(CLI::Range(0.1, 60.0));
  app.add_flag("--json", o->json, "print a JSON array instead of a table");
  return [o] { return run_status(*o); };
});

}  // namespace
}  // namespace ftwire::cli
