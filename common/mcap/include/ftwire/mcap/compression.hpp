#pragma once
/// @file Chunk compression: zstd (libzstd from Debian) or none. lz4 is a registered MCAP
/// compression too; this library names it in its error instead of reading it.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace ftwire::mcap {

enum class Compression { kNone, kZstd };

/// The Chunk record's compression field: "" or "zstd".
std::string_view compression_name(Compression c);

/// Compresses `in` into `out` (replaced). zstd level 1..19 (1: fastest).
void compress(Compression c, std::span<const std::uint8_t> in, std::vector<std::uint8_t>& out, int level = 1);

/// Decompresses a chunk's records into `out` (replaced), which must come out exactly
/// `uncompressed_size` bytes long. Returns a one-line reason on failure (unknown compression,
/// corrupt stream, wrong size).
std::optional<std::string> decompress(std::string_view compression, std::span<const std::uint8_t> in,
                                      std::uint64_t uncompressed_size, std::vector<std::uint8_t>& out);

}  // namespace ftwire::mcap
