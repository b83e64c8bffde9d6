#pragma once
/// @file MCAP writer: Header, Schemas and Channels in the data section as they are added, Messages
/// in chunks (zstd or uncompressed, CRC-32 of the uncompressed records) each followed by one
/// MessageIndex per channel, then DataEnd (CRC of the data section) and the summary section
/// (Schemas, Channels, Statistics, ChunkIndexes, SummaryOffsets) and the Footer (summary CRC).
///
/// Bytes reach the kernel with write(2) whenever a chunk closes (chunk_size reached, or flush()),
/// so a process that stops without close() — killed — leaves every closed chunk on disk; a file
/// closed with close() is complete. Not thread-safe: one writer per thread, or a lock around it.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ftwire/mcap/compression.hpp"
#include "ftwire/mcap/records.hpp"

namespace ftwire::mcap {

struct WriterOptions {
  std::string profile = "ros2";    ///< Header profile
  std::string library = "ftwire";  ///< Header library (the caller adds its version)
  Compression compression = Compression::kZstd;
  int zstd_level = 1;                ///< 1 (fastest) … 19
  std::size_t chunk_size = 1 << 20;  ///< a chunk closes once its uncompressed records reach this (bytes)
};

class Writer {
 public:
  Writer() = default;
  ~Writer();  ///< closes the file (summary written) if still open
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Creates `path` (refused if it exists) and writes the magic and the Header. One-line reason on failure.
  std::optional<std::string> open(const std::string& path, const WriterOptions& options = {});
  /// Registers a schema; returns its id (1, 2, …). Written before the next chunk.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Registers a channel on a schema id (0: none); returns its id (0, 1, …).
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  /// Appends one message to the open chunk (closing it when full). `channel_id` must come from
  /// add_channel. Returns a one-line reason when the file cannot be written (the writer then
  /// refuses everything after).
  std::optional<std::string> write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                                   std::uint64_t publish_time, std::span<const std::uint8_t> data);
  /// Closes the open chunk (if any) and hands every byte so far to the kernel.
  std::optional<std::string> flush();
  /// Last chunk, DataEnd, summary, Footer and closing magic; the file is then complete. Idempotent.
  std::optional<std::string> close();

  [[nodiscard]] bool is_open() const { return fd_ >= 0; }
  [[nodiscard]] std::uint64_t messages() const { return stats_.message_count; }
  [[nodiscard]] std::uint64_t bytes_written() const { return file_offset_; }
  /// Messages in the open chunk (not on disk yet).
  [[nodiscard]] std::uint64_t open_chunk_messages() const { return chunk_messages_; }

 private:
  std::optional<std::string> close_chunk();
  std::optional<std::string> emit(std::vector<std::uint8_t>& bytes, bool in_data_section);

  int fd_ = -1;
  std::string path_;
  WriterOptions options_;
  std::string error_;
  std::uint64_t file_offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::uint8_t> pending_;  // Schema and Channel records not yet written
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  // The open chunk.
  std::vector<std::uint8_t> chunk_records_;
  std::map<std::uint16_t, MessageIndex> chunk_index_;
  std::uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0, chunk_messages_ = 0;
  std::vector<std::uint8_t> scratch_, compressed_;
};

}  // namespace ftwire::mcap
