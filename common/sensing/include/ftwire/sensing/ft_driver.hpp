#pragma once
/// @file The F/T driver interface: `sim` (DDS topic, in the service) and `netft` (UDP) sit
/// behind it so the sensing service never knows which one it runs.
///
/// Contract for every implementation:
/// - poll() never blocks longer than its timeout and returns samples in strictly increasing
///   sequence order (older or duplicate samples are dropped and counted, never published).
/// - Problems are reported through DriverStats and per-sample flags, never by throwing.
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

/// Counters and state of a driver since start().
struct DriverStats {
  bool running = false;             ///< between a successful start() and stop()
  bool stale = false;               ///< no sample for longer than the staleness timeout
  std::uint64_t received = 0;       ///< datagrams / messages received (valid or not)
  std::uint64_t published = 0;      ///< samples returned by poll()
  std::uint64_t lost = 0;           ///< samples missing from sequence gaps
  std::uint64_t reordered = 0;      ///< samples older than the last published one (dropped)
  std::uint64_t duplicates = 0;     ///< samples with the last published sequence (dropped)
  std::uint64_t malformed = 0;      ///< datagrams of the wrong size / unparseable (dropped)
  std::uint64_t resyncs = 0;        ///< sequence restarts accepted (device reboot, wrap-around)
  std::uint64_t stale_events = 0;   ///< transitions into the stale state
  std::int64_t last_sample_ns = 0;  ///< stamp of the last published sample, ns (0 = none)
  std::string last_error;           ///< last socket / protocol error, one line ("" = none)
};

/// Called once per sample, in order.
using SampleCallback = std::function<void(const WrenchSample&)>;

/// Abstract F/T source.
class FtDriver {
 public:
  virtual ~FtDriver() = default;

  /// Short name for logs ("netft", "sim").
  [[nodiscard]] virtual std::string name() const = 0;
  /// Opens the source and starts streaming. Returns a one-line error on failure.
  [[nodiscard]] virtual std::optional<std::string> start() = 0;
  /// Stops streaming (Net F/T: sends the stop request) and releases resources. Idempotent.
  virtual void stop() = 0;
  /// Waits at most `timeout` for data and appends every new sample to `out` (in sequence
  /// order). Returns the number appended; 0 on timeout or when not running.
  virtual std::size_t poll(std::vector<WrenchSample>& out, std::chrono::milliseconds timeout) = 0;
  /// Snapshot of the counters.
  [[nodiscard]] virtual DriverStats stats() const = 0;

  /// Convenience: poll() and hand each sample to `cb`. Returns the number of samples.
  std::size_t poll(const SampleCallback& cb, std::chrono::milliseconds timeout) {
    buffer_.clear();
    const std::size_t n = poll(buffer_, timeout);
    for (const auto& s : buffer_) cb(s);
    return n;
  }

 private:
  std::vector<WrenchSample> buffer_;
};

}  // namespace ftwire::sensing
