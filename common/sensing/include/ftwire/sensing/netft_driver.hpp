#pragma once
/// @file ATI Net F/T driver: RDT over UDP (rdt_protocol.hpp), non-blocking.
///
/// start() opens a UDP socket connected to the sensor (so only its datagrams are received)
/// and sends "start real-time streaming"; poll() waits with ::poll() for at most its timeout
/// and drains every queued datagram. Lost (gaps), reordered (older → dropped), duplicate and
/// malformed (wrong size → dropped) datagrams are counted in DriverStats and flagged on the
/// next published sample (kFlagGap, kFlagMalformed). If nothing arrives for stale_timeout the
/// driver reports stale and re-sends the start request (UDP may have lost it) at that period.
/// stop() sends the stop request and closes the socket.
///
/// WrenchSample::sequence is the RDT sequence extended to 64 bits: its low 32 bits are the RDT
/// sequence, the high bits count the times it went back (a wrap of the 32-bit counter, a resync
/// after a device restart, a restart of the driver), so the published sequence always increases.
#include <functional>
#include <string>

#include "ftwire/sensing/ft_driver.hpp"
#include "ftwire/sensing/rdt_protocol.hpp"
#include "ftwire/sensing/sequence_tracker.hpp"

namespace ftwire::sensing {

struct NetFtConfig {
  std::string address = "192.168.1.1";  ///< sensor IPv4 address (dotted quad)
  std::uint16_t port = rdt::kDefaultPort;
  /// Calibration constants of the sensor (its web page / netftapi.xml): counts per N and per
  /// N·m. Must be > 0.
  double counts_per_force = 1000000.0;
  double counts_per_torque = 1000000.0;
  /// No sample for this long → stale (and the start request is re-sent), s.
  double stale_timeout_s = 0.1;
  /// Device status bits that raise kFlagDeviceStatus (ATI: any non-zero bit is an error).
  std::uint32_t status_mask = 0xFFFFFFFFu;
  /// Sequence distance below which an older sample counts as reordered (else a resync).
  std::uint32_t reorder_window = 1000;
  /// Samples requested per start (0 = infinite, the normal case).
  std::uint32_t sample_count = 0;

  /// One-line error if a field is out of range, nothing when valid.
  [[nodiscard]] std::optional<std::string> validate() const;
};

class NetFtDriver final : public FtDriver {
 public:
  /// Clock for sample stamps, ns. Default: std::chrono::system_clock.
  using Clock = std::function<std::int64_t()>;

  explicit NetFtDriver(NetFtConfig config, Clock clock = {});
  ~NetFtDriver() override;
  NetFtDriver(const NetFtDriver&) = delete;
  NetFtDriver& operator=(const NetFtDriver&) = delete;

  [[nodiscard]] std::string name() const override { return "netft"; }
  [[nodiscard]] std::optional<std::string> start() override;
  void stop() override;
  using FtDriver::poll;
  std::size_t poll(std::vector<WrenchSample>& out, std::chrono::milliseconds timeout) override;
  [[nodiscard]] DriverStats stats() const override { return stats_; }

  /// Sends an RDT request (e.g. kSetSoftwareBias: the device tares itself). Error line on failure.
  [[nodiscard]] std::optional<std::string> send_command(rdt::Command cmd, std::uint32_t count = 0);

 private:
  void handle_datagram(const std::uint8_t* data, std::size_t size, std::vector<WrenchSample>& out);
  void update_stale(std::int64_t now_steady_ns);

  NetFtConfig config_;
  Clock clock_;
  int fd_ = -1;
  SequenceTracker tracker_;
  DriverStats stats_;
  std::uint32_t pending_flags_ = 0;      ///< flags for the next published sample
  std::uint64_t epoch_ = 0;              ///< high 32 bits of the published sequence
  std::uint64_t last_published_ = 0;     ///< sequence of the last published sample
  bool published_any_ = false;           ///< last_published_ is set
  std::int64_t last_rx_steady_ns_ = 0;   ///< steady time of the last accepted sample (or start)
  std::int64_t last_start_sent_ns_ = 0;  ///< steady time the start request was last sent
};

}  // namespace ftwire::sensing
