// Net F/T RDT driver against a fake device: a UDP server on 127.0.0.1 (ephemeral port) in a
// thread of this test. Also the push-fed (sim) driver.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "ftwire/sensing/flags.hpp"
#include "ftwire/sensing/netft_driver.hpp"
#include "ftwire/sensing/pipeline.hpp"
#include "ftwire/sensing/queued_driver.hpp"

namespace ftwire::sensing {
namespace {

using namespace std::chrono_literals;

/// Fake RDT device: records requests, streams what the test tells it to.
class FakeRdtDevice {
 public:
  FakeRdtDevice() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    sa.sin_port = 0;  // ephemeral: parallel runs never collide
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa) != 0) return;
    socklen_t len = sizeof sa;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&sa), &len);
    port_ = ntohs(sa.sin_port);
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeRdtDevice() {
    quit_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  FakeRdtDevice(const FakeRdtDevice&) = delete;
  FakeRdtDevice& operator=(const FakeRdtDevice&) = delete;

  [[nodiscard]] std::uint16_t port() const { return port_; }

  /// Waits until `n` requests with `cmd` were received.
  bool wait_for(rdt::Command cmd, int n, std::chrono::milliseconds timeout = 2000ms) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_locked(cmd) >= n; });
  }
  int count(rdt::Command cmd) {
    std::lock_guard lock(mutex_);
    return count_locked(cmd);
  }
  int invalid_requests() {
    std::lock_guard lock(mutex_);
    return invalid_;
  }

  void send_bytes(const std::uint8_t* data, std::size_t n) {
    sockaddr_in peer;
    {
      std::lock_guard lock(mutex_);
      peer = peer_;
    }
    ::sendto(fd_, data, n, 0, reinterpret_cast<sockaddr*>(&peer), sizeof peer);
  }
  void send_record(std::uint32_t seq, const std::array<std::int32_t, 6>& counts = {},
                   std::uint32_t status = 0) {
    rdt::Record r;
    r.rdt_sequence = seq;
    r.ft_sequence = seq * 10;
    r.status = status;
    r.counts = counts;
    const auto b = rdt::encode_record(r);
    send_bytes(b.data(), b.size());
  }

 private:
  int count_locked(rdt::Command cmd) const {
    int n = 0;
    for (auto c : commands_) n += (c == static_cast<std::uint16_t>(cmd)) ? 1 : 0;
    return n;
  }
  void loop() {
    std::array<std::uint8_t, 64> buf{};
    while (!quit_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) <= 0) continue;
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n < 0) continue;
      const auto req = rdt::decode_request({buf.data(), static_cast<std::size_t>(n)});
      {
        std::lock_guard lock(mutex_);
        if (!req) {
          ++invalid_;
        } else {
          commands_.push_back(req->command);
          peer_ = from;
        }
      }
      cv_.notify_all();
    }
  }

  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> quit_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::vector<std::uint16_t> commands_;
  sockaddr_in peer_{};
  int invalid_ = 0;
};

NetFtConfig config_for(const FakeRdtDevice& dev) {
  NetFtConfig c;
  c.address = "127.0.0.1";
  c.port = dev.port();
  c.counts_per_force = 1000.0;
  c.counts_per_torque = 100000.0;
  c.stale_timeout_s = 0.1;
  return c;
}

/// Polls until `n` samples were collected or 2 s passed.
std::vector<WrenchSample> collect(FtDriver& d, std::size_t n) {
  std::vector<WrenchSample> out;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (out.size() < n && std::chrono::steady_clock::now() < deadline) d.poll(out, 20ms);
  return out;
}

// ---------------------------------------------------------------- protocol
TEST(RdtProtocol, RequestAndRecordEncodingIsBigEndian) {
  const auto req = rdt::encode_request(rdt::Command::kStartRealtime, 0x01020304);
  EXPECT_EQ(req, (std::array<std::uint8_t, 8>{0x12, 0x34, 0x00, 0x02, 0x01, 0x02, 0x03, 0x04}));
  const auto back = rdt::decode_request(req);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->command, 2);
  EXPECT_EQ(back->sample_count, 0x01020304u);
  const std::array<std::uint8_t, 8> bad_header{0x43, 0x21, 0, 2, 0, 0, 0, 0};
  EXPECT_FALSE(rdt::decode_request(bad_header));

  rdt::Record r{0xA1B2C3D4, 7, 0x80000000u, {-1, 2, -300000, 4, -5, 6}};
  const auto b = rdt::encode_record(r);
  EXPECT_EQ(b[0], 0xA1);
  EXPECT_EQ(b[3], 0xD4);
  EXPECT_EQ(b[12], 0xFF);  // Fx = −1 two's complement
  const auto recs = rdt::decode_datagram(b);
  ASSERT_TRUE(recs && recs->size() == 1);
  EXPECT_EQ((*recs)[0].rdt_sequence, 0xA1B2C3D4u);
  EXPECT_EQ((*recs)[0].status, 0x80000000u);
  EXPECT_EQ((*recs)[0].counts, r.counts);
  EXPECT_FALSE(rdt::decode_datagram(std::span<const std::uint8_t>(b.data(), 35)));
  EXPECT_FALSE(rdt::decode_datagram(std::span<const std::uint8_t>()));
  // Counts → torque-first wrench.
  const Vec6 w = rdt::to_wrench(r, 1000.0, 100000.0);
  EXPECT_DOUBLE_EQ(w(0), 4 / 100000.0);
  EXPECT_DOUBLE_EQ(w(2), 6 / 100000.0);
  EXPECT_DOUBLE_EQ(w(3), -1 / 1000.0);
  EXPECT_DOUBLE_EQ(w(5), -300.0);
}

TEST(SequenceTracker, GapsReorderWrapAndResync) {
  SequenceTracker t(100);
  EXPECT_EQ(t.update(10).verdict, SequenceTracker::Verdict::kAccept);
  EXPECT_EQ(t.update(13).lost, 2u);
  EXPECT_EQ(t.update(12).verdict, SequenceTracker::Verdict::kReordered);
  EXPECT_EQ(t.update(13).verdict, SequenceTracker::Verdict::kDuplicate);
  t.reset();
  t.update(0xFFFFFFFEu);
  const auto w = t.update(1);  // wraps: 0xFFFFFFFF and 0 lost
  EXPECT_EQ(w.verdict, SequenceTracker::Verdict::kAccept);
  EXPECT_EQ(w.lost, 2u);
  t.update(5000);
  const auto r = t.update(3);  // far in the past: device restarted
  EXPECT_EQ(r.verdict, SequenceTracker::Verdict::kAccept);
  EXPECT_TRUE(r.resync);
}

// ---------------------------------------------------------------- driver vs fake device
TEST(NetFtDriver, StartStreamConvertAndStop) {
  FakeRdtDevice dev;
  ASSERT_NE(dev.port(), 0);
  NetFtDriver d(config_for(dev));
  ASSERT_EQ(d.start(), std::nullopt);
  ASSERT_TRUE(dev.wait_for(rdt::Command::kStartRealtime, 1));
  for (std::uint32_t s = 1; s <= 5; ++s) dev.send_record(s, {1000, -2000, 3000, 100000, 0, -50000});
  const auto out = collect(d, 5);
  ASSERT_EQ(out.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(out[k].sequence, k + 1);
    EXPECT_EQ(out[k].flags, 0u);
    EXPECT_GT(out[k].stamp_ns, 0);
    const Vec6 expected = (Vec6() << 1.0, 0.0, -0.5, 1.0, -2.0, 3.0).finished();
    EXPECT_LT((out[k].wrench - expected).norm(), 1e-12);
  }
  auto st = d.stats();
  EXPECT_TRUE(st.running);
  EXPECT_EQ(st.published, 5u);
  EXPECT_EQ(st.lost + st.reordered + st.malformed, 0u);
  d.stop();
  EXPECT_TRUE(dev.wait_for(rdt::Command::kStop, 1));
  EXPECT_FALSE(d.stats().running);
  std::vector<WrenchSample> after;
  EXPECT_EQ(d.poll(after, 10ms), 0u);  // stopped: returns at once
  d.stop();                            // idempotent
  EXPECT_EQ(dev.count(rdt::Command::kStop), 1);
  EXPECT_EQ(dev.invalid_requests(), 0);
}

TEST(NetFtDriver, LostReorderedDuplicateMalformed) {
  FakeRdtDevice dev;
  NetFtDriver d(config_for(dev));
  ASSERT_EQ(d.start(), std::nullopt);
  ASSERT_TRUE(dev.wait_for(rdt::Command::kStartRealtime, 1));
  dev.send_record(1);
  dev.send_record(2);
  dev.send_record(5);  // 3, 4 lost
  dev.send_record(4);  // late: older than 5 → dropped
  dev.send_record(5);  // duplicate → dropped
  const std::uint8_t junk[20] = {1, 2, 3};
  dev.send_bytes(junk, sizeof junk);  // malformed
  std::array<std::uint8_t, 37> long_one{};
  dev.send_bytes(long_one.data(), long_one.size());  // malformed (not a multiple of 36)
  dev.send_record(6);
  // Buffered-mode datagram: two records at once.
  std::vector<std::uint8_t> two;
  for (std::uint32_t s : {7u, 8u}) {
    rdt::Record r;
    r.rdt_sequence = s;
    const auto b = rdt::encode_record(r);
    two.insert(two.end(), b.begin(), b.end());
  }
  dev.send_bytes(two.data(), two.size());
  dev.send_record(9, {}, 0x80010000u);  // device error bits
  const auto out = collect(d, 7);
  ASSERT_EQ(out.size(), 7u);
  std::vector<std::uint64_t> seqs;
  for (const auto& s : out) seqs.push_back(s.sequence);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 5, 6, 7, 8, 9}));  // never out of order
  EXPECT_EQ(out[2].flags, kFlagGap);
  EXPECT_EQ(out[3].flags, kFlagMalformed);
  EXPECT_EQ(out[4].flags, 0u);
  EXPECT_EQ(out[6].flags, kFlagDeviceStatus);
  EXPECT_EQ(out[6].device_status, 0x80010000u);
  const auto st = d.stats();
  EXPECT_EQ(st.lost, 2u);
  EXPECT_EQ(st.reordered, 1u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.malformed, 2u);
  EXPECT_EQ(st.received, 10u);
  EXPECT_EQ(st.published, 7u);
  EXPECT_NE(st.last_error.find("malformed"), std::string::npos);
}

TEST(NetFtDriver, SilentDeviceGoesStaleAndStartIsResent) {
  FakeRdtDevice dev;
  NetFtDriver d(config_for(dev));  // stale after 0.1 s
  ASSERT_EQ(d.start(), std::nullopt);
  ASSERT_TRUE(dev.wait_for(rdt::Command::kStartRealtime, 1));
  dev.send_record(1);
  ASSERT_EQ(collect(d, 1).size(), 1u);
  PipelineConfig pc;
  pc.faults.stale_timeout_s = 0.1;
  Pipeline p(pc);
  std::vector<WrenchSample> out;
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<ProcessedSample> heartbeat;
  p.process(WrenchSample{d.stats().last_sample_ns, 1, Vec6::Zero(), 0, 0});
  // The device says nothing more; poll as a service would, with a short timeout.
  while (std::chrono::steady_clock::now() - t0 < 400ms) {
    const auto before = std::chrono::steady_clock::now();
    d.poll(out, 20ms);
    EXPECT_LT(std::chrono::steady_clock::now() - before, 200ms);  // never hangs
    const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                            std::chrono::system_clock::now().time_since_epoch())
                            .count();
    if (auto hb = p.check_stale(now_ns)) heartbeat = hb;
  }
  EXPECT_TRUE(out.empty());
  const auto st = d.stats();
  EXPECT_TRUE(st.stale);
  EXPECT_EQ(st.stale_events, 1u);
  ASSERT_TRUE(heartbeat);
  EXPECT_TRUE(heartbeat->flags & kFlagStale);
  EXPECT_GE(dev.count(rdt::Command::kStartRealtime), 2);  // re-requested while silent
  // Device comes back: stale clears.
  dev.send_record(2);
  ASSERT_EQ(collect(d, 1).size(), 1u);
  EXPECT_FALSE(d.stats().stale);
}

TEST(NetFtDriver, NoDeviceNeverHangs) {
  std::uint16_t port = 0;
  {
    FakeRdtDevice gone;  // take an ephemeral port, then close it
    port = gone.port();
  }
  NetFtConfig c;
  c.address = "127.0.0.1";
  c.port = port;
  NetFtDriver d(c);
  ASSERT_EQ(d.start(), std::nullopt);  // UDP: nothing to connect to yet
  std::vector<WrenchSample> out;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 5; ++k) d.poll(out, 30ms);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  EXPECT_TRUE(out.empty());
}

TEST(NetFtDriver, BadConfigIsOneLineError) {
  NetFtConfig c;
  c.address = "sensor.local";
  auto err = NetFtDriver(c).start();
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("address"), std::string::npos);
  c = {};
  c.counts_per_force = 0;
  err = NetFtDriver(c).start();
  ASSERT_TRUE(err);
  EXPECT_NE(err->find("counts_per_force"), std::string::npos);
}

// ---------------------------------------------------------------- push-fed (sim) driver
TEST(QueuedDriver, OrderingCountersCallbackAndStale) {
  QueuedDriverConfig c;
  c.stale_timeout_s = 0.05;
  QueuedDriver d(c);
  d.push(WrenchSample{});  // not running: ignored
  ASSERT_EQ(d.start(), std::nullopt);
  std::thread producer([&] {
    for (std::uint64_t s : {1, 2, 4, 3, 4, 5})
      d.push(WrenchSample{static_cast<std::int64_t>(s), s, Vec6::Zero(), 0, 0});
    d.push_malformed("wrong frame_id");
    d.push(WrenchSample{6, 6, Vec6::Constant(std::nan("")), 0, 0});  // passed on; the pipeline flags it
  });
  producer.join();
  std::vector<std::uint64_t> seqs;
  std::vector<std::uint32_t> flags;
  d.poll(
      [&](const WrenchSample& s) {
        seqs.push_back(s.sequence);
        flags.push_back(s.flags);
      },
      100ms);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{1, 2, 4, 5, 6}));
  EXPECT_EQ(flags[2], kFlagGap);
  EXPECT_EQ(flags[4], kFlagMalformed);
  const auto st = d.stats();
  EXPECT_EQ(st.lost, 1u);
  EXPECT_EQ(st.reordered, 1u);
  EXPECT_EQ(st.duplicates, 1u);
  EXPECT_EQ(st.malformed, 1u);
  std::vector<WrenchSample> out;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(d.poll(out, 80ms), 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 500ms);
  EXPECT_TRUE(d.stats().stale);
  d.stop();
}

}  // namespace
}  // namespace ftwire::sensing
