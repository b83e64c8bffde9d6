#include "ftwire/dds/handshake_watch.hpp"

#include <algorithm>

#include "ftwire/dds/health.hpp"

namespace ftwire::dds {

HandshakeWatch::HandshakeWatch(std::vector<std::string> services, std::string observer)
    : services_(std::move(services)), observer_(std::move(observer)) {}

void HandshakeWatch::add(const wire_msgs::msg::Health& h) { last_[h.service()] = h; }

std::ptrdiff_t HandshakeWatch::place(const std::string& name) const {
  return std::find(services_.begin(), services_.end(), name) - services_.begin();
}

bool HandshakeWatch::complete(Clock::time_point now) {
  const auto known = static_cast<std::ptrdiff_t>(services_.size());
  // Each service must count the others and the observer (no services: vacuously complete).
  const std::size_t others = services_.empty() ? 0 : services_.size() - 1;
  const std::size_t expected = others + (observer_.empty() ? 0 : 1);
  bool done = true;
  stall_.reset();
  std::map<std::pair<std::string, std::string>, Clock::time_point> still;
  for (const auto& name : services_) {
    const auto it = last_.find(name);
    if (it == last_.end()) {
      done = false;
      continue;
    }
    const auto& h = it->second;
    const auto state = static_cast<HealthState>(h.state());
    if ((state != HealthState::kOk && state != HealthState::kDegraded) || h.peers() < expected) done = false;
    for (const auto& p : h.peers_unauthenticated()) {
      if (place(p) == known && p != observer_) continue;  // not ours: a stranger's business
      done = false;
      const auto key = std::make_pair(name, p);
      const auto seen = pending_.count(key) == 1 ? pending_.at(key) : now;
      still[key] = seen;
      if (!stall_ && std::chrono::duration<double>(now - seen).count() >= kHandshakeStallS) {
        const bool restart_reporter = p == observer_ || place(name) > place(p);
        stall_ = Stall{name, p, restart_reporter ? name : p};
      }
    }
  }
  pending_ = std::move(still);
  return done;
}

void HandshakeWatch::reset() {
  last_.clear();
  pending_.clear();
  stall_.reset();
}

}  // namespace ftwire::dds
