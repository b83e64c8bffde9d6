#include "ftwire/dds/health.hpp"

#include <unistd.h>

#include <array>
#include <cstdio>

#include "ftwire/dds/process_stats.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/version.hpp"

namespace ftwire::dds {

HealthPublisher::HealthPublisher(std::shared_ptr<Participant> participant, std::string service,
                                 double rate_hz, double degraded_hold_s)
    : participant_(participant),
      writer_(std::move(participant), topics::kHealth, Role::kHealth),
      service_(std::move(service)),
      period_s_(rate_hz > 0.0 ? 1.0 / rate_hz : 1.0),
      degraded_hold_s_(degraded_hold_s),
      last_cpu_(cpu_seconds()),
      start_(std::chrono::steady_clock::now()),
      last_report_(start_) {
  std::array<char, 256> buf{};
  gethostname(buf.data(), buf.size() - 1);
  host_ = buf.data();
  thread_ = std::thread([this] { run(); });
}

HealthPublisher::~HealthPublisher() { stop(); }

void HealthPublisher::set_error(const std::string& e) {
  {
    std::lock_guard lock(mutex_);
    last_error_ = e;
    last_error_at_ = std::chrono::steady_clock::now();
  }
  HealthState expected = HealthState::kOk;
  if (state_.compare_exchange_strong(expected, HealthState::kDegraded)) degraded_by_error_.store(true);
}

void HealthPublisher::publish_now() {
  // From the thread and from callers alike: last_report_, last_in_, … belong to one report at a time.
  std::lock_guard report(report_mutex_);
  const auto now = std::chrono::steady_clock::now();
  const double dt = std::max(1e-6, std::chrono::duration<double>(now - last_report_).count());
  const std::uint64_t in = in_.load();
  const std::uint64_t out = out_.load();
  const double cpu = cpu_seconds();
  wire_msgs::msg::Health h;
  h.header().stamp(to_msg_time(now_ns()));
  h.service(service_);
  h.host(host_);
  h.pid(static_cast<uint32_t>(getpid()));
  if (degraded_by_error_.load()) {
    std::lock_guard lock(mutex_);
    if (std::chrono::duration<double>(now - last_error_at_).count() >= degraded_hold_s_) {
      HealthState expected = HealthState::kDegraded;
      if (state_.compare_exchange_strong(expected, HealthState::kOk)) degraded_by_error_.store(false);
    }
  }
  HealthState state = state_.load();
  h.rate_in(static_cast<double>(in - last_in_) / dt);
  h.rate_out(static_cast<double>(out - last_out_) / dt);
  const auto peers = participant_->peers();
  h.peers(static_cast<uint32_t>(peers.size()));
  std::string stalled;
  for (const auto& p : peers) {
    if (p.authenticated || p.refused) continue;
    h.peers_unauthenticated().push_back(p.name);
    if (stalled.empty() && p.age_s >= kHandshakeStallS) {
      char age[32];
      std::snprintf(age, sizeof age, "%.1f", p.age_s);
      stalled = "DDS Security handshake with '" + p.name + "' not complete " + age + " s after its discovery";
    }
  }
  if (!stalled.empty() && state == HealthState::kOk) state = HealthState::kDegraded;
  h.state(static_cast<uint8_t>(state));
  {
    std::lock_guard lock(mutex_);
    h.last_error(last_error_.empty() ? stalled : last_error_);
  }
  h.rss_mib(resident_mib());
  h.cpu_percent(100.0 * (cpu - last_cpu_) / dt);
  h.uptime(std::chrono::duration<double>(now - start_).count());
  h.version(kVersion);
  writer_.publish(h);
  last_in_ = in;
  last_out_ = out;
  last_cpu_ = cpu;
  last_report_ = now;
}

void HealthPublisher::run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    cv_.wait_for(lock, std::chrono::duration<double>(period_s_), [this] { return stopping_; });
    if (stopping_) break;
    lock.unlock();
    publish_now();
    lock.lock();
  }
}

void HealthPublisher::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  state_.store(HealthState::kStopping);
  publish_now();
}

}  // namespace ftwire::dds
