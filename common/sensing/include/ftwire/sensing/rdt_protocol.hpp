#pragma once
/// @file ATI Net F/T "Raw Data Transfer" (RDT) wire format, UDP port 49152, big-endian.
///
/// Request (host → sensor), 8 bytes: uint16 header 0x1234, uint16 command, uint32 sample count
/// (0 = stream until stopped). Record (sensor → host), 36 bytes: uint32 rdt_sequence,
/// uint32 ft_sequence, uint32 status, int32 Fx, Fy, Fz, Tx, Ty, Tz in counts. Buffered mode
/// packs several records in one datagram; any positive multiple of 36 bytes is accepted.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing::rdt {

inline constexpr std::uint16_t kDefaultPort = 49152;
inline constexpr std::uint16_t kHeader = 0x1234;
inline constexpr std::size_t kRequestSize = 8;
inline constexpr std::size_t kRecordSize = 36;

/// RDT commands.
enum class Command : std::uint16_t {
  kStop = 0x0000,            ///< stop streaming
  kStartRealtime = 0x0002,   ///< start high-speed real-time streaming
  kStartBuffered = 0x0003,   ///< start high-speed buffered streaming
  kStartMultiUnit = 0x0004,  ///< start multi-unit streaming
  kResetThresholdLatch = 0x0041,
  kSetSoftwareBias = 0x0042,
};

/// One record, fields as sent (counts).
struct Record {
  std::uint32_t rdt_sequence = 0;
  std::uint32_t ft_sequence = 0;
  std::uint32_t status = 0;
  std::array<std::int32_t, 6> counts{};  ///< Fx, Fy, Fz, Tx, Ty, Tz (device order, counts)
};

/// Encodes a request datagram.
std::array<std::uint8_t, kRequestSize> encode_request(Command cmd, std::uint32_t sample_count = 0);
/// Decodes a request; nothing if the size or header is wrong.
struct Request {
  std::uint16_t command = 0;
  std::uint32_t sample_count = 0;
};
std::optional<Request> decode_request(std::span<const std::uint8_t> bytes);

/// Encodes one 36-byte record (used by tests and the fake device).
std::array<std::uint8_t, kRecordSize> encode_record(const Record& r);
/// Decodes a datagram into records; nothing if its size is not a positive multiple of 36.
std::optional<std::vector<Record>> decode_datagram(std::span<const std::uint8_t> bytes);

/// Converts counts to a torque-first wrench (τx, τy, τz, fx, fy, fz), N·m and N, in the
/// sensor frame: f = counts / counts_per_force, τ = counts / counts_per_torque.
Vec6 to_wrench(const Record& r, double counts_per_force, double counts_per_torque);

}  // namespace ftwire::sensing::rdt
