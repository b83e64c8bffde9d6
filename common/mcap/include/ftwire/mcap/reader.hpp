#pragma once
/// @file MCAP reader: reads a whole file into memory and checks it — the magic at both ends, every
/// record's length against the file, the data section CRC (DataEnd), every chunk's CRC and
/// decompressed size, the summary CRC (Footer), that every message's channel and every channel's
/// schema is defined, and the summary's Statistics against what the data section holds. Any
/// defect is one line naming the file, the byte offset and what is wrong; nothing is returned from
/// a file that fails. zstd and uncompressed chunks; Attachment and Metadata records are skipped.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/mcap/records.hpp"

namespace ftwire::mcap {

/// One message, its bytes copied out of the chunk.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< ns since epoch
  std::uint64_t publish_time = 0;  ///< ns since epoch
  std::vector<std::uint8_t> data;
};

struct Recording {
  Header header;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::vector<Message> messages;         ///< in file order
  std::optional<Statistics> statistics;  ///< from the summary, when the file has one
  std::vector<ChunkIndex> chunk_indexes;
  std::uint64_t chunks = 0;
};

/// Reads and checks `path`; on failure `error` holds the one-line reason and the result is empty.
std::optional<Recording> read_file(const std::string& path, std::string& error);
/// The same on bytes in memory (`name` stands for the file in error messages).
std::optional<Recording> read_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                    std::string& error);

}  // namespace ftwire::mcap
