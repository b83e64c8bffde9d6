#pragma once
/// @file Watches a set of services under DDS Security until each has authenticated every other,
/// from their Health reports (Health.peers, Health.peers_unauthenticated), and names a handshake
/// that stalled together with the service to restart for it. One policy for every launcher:
/// `ftwire demo/run` (services/cli/system) and the security integration test use it.
#include <wire_msgs/msg/HealthPubSubTypes.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ftwire::dds {

class HandshakeWatch {
 public:
  using Clock = std::chrono::steady_clock;

  /// A handshake pending for at least kHandshakeStallS (s) as `reporter` sees it.
  struct Stall {
    std::string reporter;  ///< the service whose Health names the peer as unauthenticated
    std::string peer;      ///< the participant it names
    std::string restart;   ///< the service to restart: the later started of the two services, or
                           ///< the reporter when the peer is the observer (which is not restarted)
  };

  /// `services`: participant names in start order; `observer`: the launcher's own participant
  /// name, which every service must also have authenticated ("" when there is none). Peers
  /// outside these (an operator's CLI, a refused stranger) are ignored.
  HandshakeWatch(std::vector<std::string> services, std::string observer);

  /// Takes a Health report (only the newest per service counts).
  void add(const wire_msgs::msg::Health& h);

  /// Re-evaluates at `now`: true when every service reports ok or degraded, counts at least the
  /// other services (and the observer) as peers and none of them as unauthenticated.
  bool complete(Clock::time_point now);

  /// After complete(now): the first (reporter, peer) pair pending for ≥ kHandshakeStallS s.
  [[nodiscard]] std::optional<Stall> stalled() const { return stall_; }

  /// Forgets every report and pending time: to call after restarting a service (reports from
  /// before name its old participant).
  void reset();

 private:
  [[nodiscard]] std::ptrdiff_t place(const std::string& name) const;
  std::vector<std::string> services_;
  std::string observer_;
  std::map<std::string, wire_msgs::msg::Health> last_;
  std::map<std::pair<std::string, std::string>, Clock::time_point> pending_;  ///< first seen
  std::optional<Stall> stall_;
};

}  // namespace ftwire::dds
