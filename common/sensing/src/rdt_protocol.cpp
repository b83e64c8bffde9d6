#include "ftwire/sensing/rdt_protocol.hpp"

namespace ftwire::sensing::rdt {
namespace {

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v & 0xFFu);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>((v >> (24 - 8 * i)) & 0xFFu);
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((static_cast<unsigned>(p[0]) << 8) | static_cast<unsigned>(p[1]));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

}  // namespace

std::array<std::uint8_t, kRequestSize> encode_request(Command cmd, std::uint32_t sample_count) {
  std::array<std::uint8_t, kRequestSize> b{};
  put_u16(b.data(), kHeader);
  put_u16(b.data() + 2, static_cast<std::uint16_t>(cmd));
  put_u32(b.data() + 4, sample_count);
  return b;
}

std::optional<Request> decode_request(std::span<const std::uint8_t> bytes) {
  if (bytes.size() != kRequestSize || get_u16(bytes.data()) != kHeader) return std::nullopt;
  return Request{get_u16(bytes.data() + 2), get_u32(bytes.data() + 4)};
}

std::array<std::uint8_t, kRecordSize> encode_record(const Record& r) {
  std::array<std::uint8_t, kRecordSize> b{};
  put_u32(b.data(), r.rdt_sequence);
  put_u32(b.data() + 4, r.ft_sequence);
  put_u32(b.data() + 8, r.status);
  for (std::size_t i = 0; i < 6; ++i) put_u32(b.data() + 12 + 4 * i, static_cast<std::uint32_t>(r.counts[i]));
  return b;
}

std::optional<std::vector<Record>> decode_datagram(std::span<const std::uint8_t> bytes) {
  if (bytes.empty() || bytes.size() % kRecordSize != 0) return std::nullopt;
  std::vector<Record> out(bytes.size() / kRecordSize);
  for (std::size_t k = 0; k < out.size(); ++k) {
    const std::uint8_t* p = bytes.data() + k * kRecordSize;
    Record& r = out[k];
    r.rdt_sequence = get_u32(p);
    r.ft_sequence = get_u32(p + 4);
    r.status = get_u32(p + 8);
    for (std::size_t i = 0; i < 6; ++i) r.counts[i] = static_cast<std::int32_t>(get_u32(p + 12 + 4 * i));
  }
  return out;
}

Vec6 to_wrench(const Record& r, double counts_per_force, double counts_per_torque) {
  Vec6 w;
  for (int i = 0; i < 3; ++i) {
    w(i) = static_cast<double>(r.counts[static_cast<std::size_t>(3 + i)]) / counts_per_torque;  // Tx, Ty, Tz
    w(3 + i) = static_cast<double>(r.counts[static_cast<std::size_t>(i)]) / counts_per_force;   // Fx, Fy, Fz
  }
  return w;
}

}  // namespace ftwire::sensing::rdt
