#include "ftwire/sensing/netft_driver.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "ftwire/sensing/flags.hpp"

namespace ftwire::sensing {
namespace {

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t system_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::string errno_line(const char* what) {
  return std::string("netft: ") + what + ": " + std::strerror(errno);
}

}  // namespace

std::optional<std::string> NetFtConfig::validate() const {
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1)
    return "netft: address '" + address + "' is not an IPv4 address";
  if (port == 0) return "netft: port must be > 0";
  if (!std::isfinite(counts_per_force) || counts_per_force <= 0.0)
    return "netft: counts_per_force must be > 0";
  if (!std::isfinite(counts_per_torque) || counts_per_torque <= 0.0)
    return "netft: counts_per_torque must be > 0";
  if (!std::isfinite(stale_timeout_s) || stale_timeout_s <= 0.0) return "netft: stale_timeout_s must be > 0";
  return std::nullopt;
}

NetFtDriver::NetFtDriver(NetFtConfig config, Clock clock)
    : config_(std::move(config)),
      clock_(clock ? std::move(clock) : Clock(system_ns)),
      tracker_(config_.reorder_window) {}

NetFtDriver::~NetFtDriver() { stop(); }

std::optional<std::string> NetFtDriver::start() {
  if (fd_ >= 0) return std::nullopt;  // already running
  if (auto err = config_.validate()) return err;
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd_ < 0) return stats_.last_error = errno_line("socket");
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(config_.port);
  inet_pton(AF_INET, config_.address.c_str(), &sa.sin_addr);
  // connect(): the kernel then delivers only the sensor's datagrams and send() needs no address.
  if (::connect(fd_, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) {
    stats_.last_error = errno_line("connect");
    ::close(fd_);
    fd_ = -1;
    return stats_.last_error;
  }
  stats_ = DriverStats{};
  tracker_.reset();
  pending_flags_ = 0;
  if (auto err = send_command(rdt::Command::kStartRealtime, config_.sample_count)) {
    ::close(fd_);
    fd_ = -1;
    return err;
  }
  stats_.running = true;
  last_rx_steady_ns_ = last_start_sent_ns_ = steady_ns();
  return std::nullopt;
}

void NetFtDriver::stop() {
  if (fd_ < 0) return;
  (void)send_command(rdt::Command::kStop);
  ::close(fd_);
  fd_ = -1;
  stats_.running = false;
}

std::optional<std::string> NetFtDriver::send_command(rdt::Command cmd, std::uint32_t count) {
  if (fd_ < 0) return "netft: not started";
  const auto req = rdt::encode_request(cmd, count);
  const ssize_t n = ::send(fd_, req.data(), req.size(), MSG_NOSIGNAL);
  if (n != static_cast<ssize_t>(req.size())) return stats_.last_error = errno_line("send");
  if (cmd == rdt::Command::kStartRealtime || cmd == rdt::Command::kStartBuffered)
    last_start_sent_ns_ = steady_ns();
  return std::nullopt;
}

void NetFtDriver::handle_datagram(const std::uint8_t* data, std::size_t size,
                                  std::vector<WrenchSample>& out) {
  ++stats_.received;
  const auto records = rdt::decode_datagram({data, size});
  if (!records) {
    ++stats_.malformed;
    pending_flags_ |= kFlagMalformed;
    stats_.last_error =
        "netft: malformed datagram of " + std::to_string(size) + " bytes (expected a multiple of 36)";
    return;
  }
  for (const auto& r : *records) {
    const auto v = tracker_.update(r.rdt_sequence);
    if (v.verdict == SequenceTracker::Verdict::kDuplicate) {
      ++stats_.duplicates;
      continue;
    }
    if (v.verdict == SequenceTracker::Verdict::kReordered) {
      ++stats_.reordered;
      continue;
    }
    if (v.resync) ++stats_.resyncs;
    if (v.lost > 0) {
      stats_.lost += v.lost;
      pending_flags_ |= kFlagGap;
    }
    // Extend to 64 bits: an accepted sequence that is not larger (32-bit wrap, resync after a
    // device restart, first sample after a restart of the driver) starts a new epoch, so the
    // published sequence keeps increasing (ft_driver.hpp contract).
    std::uint64_t seq = (epoch_ << 32) | r.rdt_sequence;
    if (published_any_ && seq <= last_published_) {
      ++epoch_;
      seq = (epoch_ << 32) | r.rdt_sequence;
    }
    last_published_ = seq;
    published_any_ = true;
    WrenchSample s;
    s.stamp_ns = clock_();
    s.sequence = seq;
    s.wrench = rdt::to_wrench(r, config_.counts_per_force, config_.counts_per_torque);
    s.device_status = r.status;
    s.flags = pending_flags_;
    if ((r.status & config_.status_mask) != 0) s.flags |= kFlagDeviceStatus;
    pending_flags_ = 0;
    out.push_back(s);
    ++stats_.published;
    stats_.last_sample_ns = s.stamp_ns;
    last_rx_steady_ns_ = steady_ns();
    stats_.stale = false;
  }
}

void NetFtDriver::update_stale(std::int64_t now) {
  const auto timeout_ns = static_cast<std::int64_t>(config_.stale_timeout_s * 1e9);
  if (now - last_rx_steady_ns_ <= timeout_ns) return;
  if (!stats_.stale) {
    stats_.stale = true;
    ++stats_.stale_events;
  }
  // The start request may have been lost (UDP) or the sensor rebooted: ask again, rate-limited.
  if (now - last_start_sent_ns_ > timeout_ns)
    (void)send_command(rdt::Command::kStartRealtime, config_.sample_count);
}

std::size_t NetFtDriver::poll(std::vector<WrenchSample>& out, std::chrono::milliseconds timeout) {
  if (fd_ < 0) return 0;
  const std::size_t before = out.size();
  const std::int64_t deadline =
      steady_ns() + std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
  std::array<std::uint8_t, 2048> buf{};
  for (;;) {
    // Drain everything queued without blocking.
    for (;;) {
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), MSG_DONTWAIT | MSG_TRUNC);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK) break;
        if (errno == EINTR) continue;
        // e.g. ECONNREFUSED after an ICMP port-unreachable: remember it, keep going.
        stats_.last_error = errno_line("recv");
        break;
      }
      const auto size = static_cast<std::size_t>(n);  // MSG_TRUNC: the real datagram size
      if (size > buf.size()) {
        ++stats_.received;
        ++stats_.malformed;
        pending_flags_ |= kFlagMalformed;
        stats_.last_error = "netft: oversized datagram of " + std::to_string(size) + " bytes";
        continue;
      }
      handle_datagram(buf.data(), size, out);
    }
    const std::int64_t now = steady_ns();
    update_stale(now);
    if (out.size() > before || now >= deadline) break;
    pollfd p{fd_, POLLIN, 0};
    const auto wait_ms = static_cast<int>((deadline - now + 999'999) / 1'000'000);
    const int rc = ::poll(&p, 1, wait_ms);
    if (rc < 0 && errno != EINTR) {
      stats_.last_error = errno_line("poll");
      break;
    }
  }
  return out.size() - before;
}

}  // namespace ftwire::sensing
