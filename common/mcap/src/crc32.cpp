#include "ftwire/mcap/crc32.hpp"

#include <array>

namespace ftwire::mcap {
namespace {

// Slicing-by-4 tables: kTable[0] is the classic byte-at-a-time table, kTable[k] advances k more bytes.
constexpr std::array<std::array<std::uint32_t, 256>, 4> make_tables() {
  std::array<std::array<std::uint32_t, 256>, 4> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
    t[0][i] = c;
  }
  for (std::uint32_t i = 0; i < 256; ++i)
    for (std::size_t k = 1; k < 4; ++k) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFFU];
  return t;
}
constexpr auto kTable = make_tables();

}  // namespace

std::uint32_t crc32_update(std::uint32_t crc, std::span<const std::uint8_t> data) {
  std::uint32_t c = ~crc;
  std::size_t i = 0;
  const std::size_t n = data.size();
  for (; i + 4 <= n; i += 4) {
    c ^= static_cast<std::uint32_t>(data[i]) | static_cast<std::uint32_t>(data[i + 1]) << 8 |
         static_cast<std::uint32_t>(data[i + 2]) << 16 | static_cast<std::uint32_t>(data[i + 3]) << 24;
    c = kTable[3][c & 0xFFU] ^ kTable[2][(c >> 8) & 0xFFU] ^ kTable[1][(c >> 16) & 0xFFU] ^
        kTable[0][c >> 24];
  }
  for (; i < n; ++i) c = kTable[0][(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return ~c;
}

}  // namespace ftwire::mcap
