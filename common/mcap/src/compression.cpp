#include "ftwire/mcap/compression.hpp"

#include <zstd.h>

namespace ftwire::mcap {

std::string_view compression_name(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

void compress(Compression c, std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out, int level) {
  if (c == Compression::kNone) {
    out.assign(in.begin(), in.end());
    return;
  }
  out.resize(ZSTD_compressBound(in.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), level);
  // Only a too-small destination can fail, and compressBound rules that out.
  out.resize(ZSTD_isError(n) != 0U ? 0 : n);
}

std::optional<std::string> decompress(std::string_view compression, std::span<const std::uint8_t> in,
                                      std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out) {
  // A chunk is held in memory whole: refuse sizes no writer produces rather than allocate them.
  constexpr std::uint64_t kMaxChunk = 1ULL << 30;
  if (uncompressed_size > kMaxChunk)
    return "chunk declares " + std::to_string(uncompressed_size) + " uncompressed bytes (more than 1 GiB)";
  if (compression.empty()) {
    if (in.size() != uncompressed_size)
      return "uncompressed chunk holds " + std::to_string(in.size()) + " bytes, declares " +
             std::to_string(uncompressed_size);
    out.assign(in.begin(), in.end());
    return std::nullopt;
  }
  if (compression != "zstd")
    return "chunk compression '" + std::string(compression) + "' is not supported (zstd or none)";
  out.resize(static_cast<std::size_t>(uncompressed_size));
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n) != 0U) return std::string("zstd: ") + ZSTD_getErrorName(n);
  if (n != uncompressed_size)
    return "zstd chunk decompresses to " + std::to_string(n) + " bytes, declares " +
           std::to_string(uncompressed_size);
  return std::nullopt;
}

}  // namespace ftwire::mcap
