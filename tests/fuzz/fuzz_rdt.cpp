// Fuzz harness: the ATI Net F/T RDT wire format (common/sensing rdt_protocol) and the datagram
// path of NetFtDriver, which takes whatever arrives on its UDP socket.
//
// Input: a sequence of datagrams, each as a 2-byte big-endian length (taken modulo 4097, so
// datagrams longer than the driver's 2048-byte buffer occur) followed by that many bytes (fewer
// if the input ends). Per datagram the harness checks the codec (decode → encode reproduces the
// bytes; sizes that are not a positive multiple of 36 are refused), then sends every datagram
// from a fake sensor on 127.0.0.1 (ephemeral port) to a started NetFtDriver and checks what
// poll() publishes: every datagram counted as received, the malformed ones (bad size, too long)
// counted and flagged on the next sample, each published sample one of the records just sent
// with its wrench = to_wrench(record), the status flag iff status bits are set, and sequences
// strictly increasing (ft_driver.hpp: "returns samples in strictly increasing sequence order").
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/netft_driver.hpp"
#include "ftwire/sensing/rdt_protocol.hpp"
#include "fuzz_check.hpp"

namespace {

using namespace ftwire::sensing;
using Bytes = std::span<const std::uint8_t>;

constexpr double kCountsPerForce = 1000.0;
constexpr double kCountsPerTorque = 100000.0;
constexpr std::size_t kDriverBuffer = 2048;  // netft_driver.cpp receive buffer

/// The sensor side: an unconnected UDP socket on 127.0.0.1 that learns the driver's address from
/// its start request. One for the whole run.
class FakeSensor {
 public:
  FakeSensor() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    FTWIRE_FUZZ_CHECK(fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0,
                      std::string("fake sensor socket: ") + std::strerror(errno));
    socklen_t len = sizeof sa;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
    port_ = ntohs(sa.sin_port);
    const int big = 1 << 20;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &big, sizeof big);
  }
  ~FakeSensor() { ::close(fd_); }
  FakeSensor(const FakeSensor&) = delete;
  FakeSensor& operator=(const FakeSensor&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }

  /// Drops queued requests (stop requests of the previous run).
  void drain() {
    std::array<std::uint8_t, 64> buf{};
    while (::recv(fd_, buf.data(), buf.size(), 0) >= 0) {
    }
  }
  /// Waits for the driver's start request and remembers where it came from.
  void await_start() {
    std::array<std::uint8_t, 64> buf{};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 100) <= 0) continue;
      socklen_t len = sizeof peer_;
      const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&peer_), &len);
      if (n < 0) continue;
      const auto req = rdt::decode_request({buf.data(), static_cast<std::size_t>(n)});
      FTWIRE_FUZZ_CHECK(req.has_value(), "the driver sent a request that does not decode");
      if (req->command == static_cast<std::uint16_t>(rdt::Command::kStartRealtime)) return;
    }
    FTWIRE_FUZZ_CHECK(false, "no start request from the driver within 2 s");
  }
  void send(Bytes b) {
    const ssize_t n =
        ::sendto(fd_, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    FTWIRE_FUZZ_CHECK(n == static_cast<ssize_t>(b.size()), std::string("sendto: ") + std::strerror(errno));
  }

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  sockaddr_in peer_{};
};

std::vector<Bytes> split(Bytes in) {
  std::vector<Bytes> out;
  std::size_t i = 0;
  while (i + 2 <= in.size()) {
    const std::size_t len = ((static_cast<std::size_t>(in[i]) << 8) | in[i + 1]) % 4097;
    i += 2;
    const std::size_t n = std::min(len, in.size() - i);
    out.push_back(in.subspan(i, n));
    i += n;
  }
  return out;
}

/// Codec invariants on one datagram; its records if it is well-formed for the driver.
std::vector<rdt::Record> check_codec(Bytes b) {
  const auto req = rdt::decode_request(b);
  const bool is_request = b.size() == rdt::kRequestSize && b[0] == 0x12 && b[1] == 0x34;
  FTWIRE_FUZZ_CHECK(req.has_value() == is_request, "decode_request accepted/refused wrongly");
  if (req) {
    const auto again = rdt::encode_request(static_cast<rdt::Command>(req->command), req->sample_count);
    FTWIRE_FUZZ_CHECK(std::equal(again.begin(), again.end(), b.begin()), "request round trip");
  }
  const auto recs = rdt::decode_datagram(b);
  const bool well_sized = !b.empty() && b.size() % rdt::kRecordSize == 0;
  FTWIRE_FUZZ_CHECK(recs.has_value() == well_sized, "decode_datagram accepted/refused wrongly");
  if (!recs) return {};
  FTWIRE_FUZZ_CHECK(recs->size() == b.size() / rdt::kRecordSize, "record count");
  for (std::size_t k = 0; k < recs->size(); ++k) {
    const auto e = rdt::encode_record((*recs)[k]);
    FTWIRE_FUZZ_CHECK(
        std::equal(e.begin(), e.end(), b.begin() + static_cast<std::ptrdiff_t>(k * rdt::kRecordSize)),
        "record round trip");
    const Vec6 w = rdt::to_wrench((*recs)[k], kCountsPerForce, kCountsPerTorque);
    FTWIRE_FUZZ_CHECK(w.allFinite(), "to_wrench is not finite");
  }
  return *recs;
}

bool same_wrench(const WrenchSample& s, const rdt::Record& r) {
  const Vec6 w = rdt::to_wrench(r, kCountsPerForce, kCountsPerTorque);
  return s.device_status == r.status && (s.wrench.array() == w.array()).all() &&
         static_cast<std::uint32_t>(s.sequence) == r.rdt_sequence;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static FakeSensor sensor;
  const Bytes input(data, size);
  (void)check_codec(input);  // the whole input as one datagram
  const std::vector<Bytes> datagrams = split(input);

  NetFtConfig cfg;
  cfg.address = "127.0.0.1";
  cfg.port = sensor.port();
  cfg.counts_per_force = kCountsPerForce;
  cfg.counts_per_torque = kCountsPerTorque;
  cfg.stale_timeout_s = 1000.0;  // never stale within one input
  std::int64_t now = 0;
  NetFtDriver driver(cfg, [&now] { return ++now; });
  sensor.drain();
  const auto err = driver.start();
  FTWIRE_FUZZ_CHECK(!err, err.value_or(""));
  sensor.await_start();

  std::vector<WrenchSample> out;
  std::uint64_t sent = 0;
  std::uint64_t malformed = 0;
  std::uint64_t records = 0;
  bool malformed_pending = false;
  for (const Bytes& b : datagrams) {
    const std::vector<rdt::Record> recs = check_codec(b);
    const bool bad = recs.empty() || b.size() > kDriverBuffer;
    sensor.send(b);
    ++sent;
    if (bad) {
      ++malformed;
      malformed_pending = true;
    } else {
      records += recs.size();
    }
    const std::size_t before = out.size();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (driver.stats().received < sent && std::chrono::steady_clock::now() < deadline)
      driver.poll(out, std::chrono::milliseconds(0));
    const DriverStats st = driver.stats();
    FTWIRE_FUZZ_CHECK(st.received == sent, "datagram " + std::to_string(sent) + " not received");
    FTWIRE_FUZZ_CHECK(st.malformed == malformed, "malformed count " + std::to_string(st.malformed) +
                                                     ", expected " + std::to_string(malformed));
    FTWIRE_FUZZ_CHECK(st.published == out.size(), "published count");
    FTWIRE_FUZZ_CHECK(st.published + st.duplicates + st.reordered == records, "record accounting");
    if (bad) {
      FTWIRE_FUZZ_CHECK(out.size() == before, "a malformed datagram published samples");
      continue;
    }
    // The new samples are a subsequence of this datagram's records.
    std::size_t k = 0;
    for (std::size_t i = before; i < out.size(); ++i) {
      while (k < recs.size() && !same_wrench(out[i], recs[k])) ++k;
      FTWIRE_FUZZ_CHECK(k < recs.size(), "published sample is not a record of its datagram");
      const WrenchSample& s = out[i];
      const std::uint32_t allowed = kFlagGap | kFlagMalformed | kFlagDeviceStatus;
      FTWIRE_FUZZ_CHECK((s.flags & ~allowed) == 0, "unexpected flags " + std::to_string(s.flags));
      FTWIRE_FUZZ_CHECK(((s.flags & kFlagDeviceStatus) != 0) == (recs[k].status != 0), "status flag");
      FTWIRE_FUZZ_CHECK(((s.flags & kFlagMalformed) != 0) == malformed_pending, "malformed flag");
      malformed_pending = false;
      ++k;
    }
  }
  for (std::size_t i = 1; i < out.size(); ++i) {
    FTWIRE_FUZZ_CHECK(out[i].sequence > out[i - 1].sequence,
                      "sequence " + std::to_string(out[i].sequence) + " after " +
                          std::to_string(out[i - 1].sequence) + ": not strictly increasing");
    FTWIRE_FUZZ_CHECK(out[i].stamp_ns > out[i - 1].stamp_ns, "stamps not increasing");
  }
  driver.stop();
  return 0;
}
