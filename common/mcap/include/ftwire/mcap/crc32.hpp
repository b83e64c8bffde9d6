#pragma once
/// @file CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32), the checksum MCAP
/// uses for chunks, the data section and the summary.
#include <cstdint>
#include <span>

namespace ftwire::mcap {

/// Continues a CRC: crc32_update(crc32_update(0, a), b) == CRC of a followed by b.
std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data);
inline std::uint32_t crc32(std::span<const std::uint8_t> data) { return crc32_update(0, data); }

}  // namespace ftwire::mcap
