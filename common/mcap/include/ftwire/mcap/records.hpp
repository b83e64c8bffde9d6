#pragma once
/// @file MCAP records (https://mcap.dev/spec): opcodes, the record structs this library writes and
/// reads, and their little-endian serialisation. A record on disk is `opcode (uint8) | content
/// length (uint64) | content`; strings are `uint32 length | bytes`, maps and arrays
/// `uint32 byte length | entries`. Times are nanoseconds (log_time: when recorded; publish_time:
/// when the publisher stamped it), both since the Unix epoch.
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace ftwire::mcap {

/// The 8 bytes that open and close every MCAP file: "\x89MCAP0\r\n" (format version 0).
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// Name of an opcode for error messages ("Chunk", "0x2a" when unknown).
std::string opcode_name(std::uint8_t op);

struct Header {
  std::string profile;  ///< "ros2" for ROS 2 recordings
  std::string library;  ///< who wrote the file
};

struct Footer {
  std::uint64_t summary_start = 0;         ///< file offset of the summary section, 0: none
  std::uint64_t summary_offset_start = 0;  ///< file offset of the first SummaryOffset, 0: none
  std::uint32_t summary_crc = 0;  ///< CRC-32 of summary start … summary_offset_start field, 0: none
};

struct Schema {
  std::uint16_t id = 0;  ///< > 0 (0 means "no schema" in a Channel)
  std::string name;      ///< e.g. "wire_msgs/msg/WireState"
  std::string encoding;  ///< e.g. "ros2msg"
  std::string data;      ///< the schema text or bytes
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;             ///< e.g. "/wire/ft"
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

/// A Message record's fields; `data` is a view into the buffer it was parsed from or written from.
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< ns since epoch
  std::uint64_t publish_time = 0;  ///< ns since epoch
  std::span<const std::uint8_t> data;
};

struct Chunk {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;     ///< 0: not computed
  std::string compression;                ///< "", "zstd" or "lz4"
  std::span<const std::uint8_t> records;  ///< compressed records
};

struct MessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>>
      records;  ///< (log_time, offset in the chunk's records)
};

struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;  ///< file offset of the Chunk record's opcode
  std::uint64_t chunk_length = 0;        ///< the whole Chunk record (opcode, length, content)
  std::map<std::uint16_t, std::uint64_t>
      message_index_offsets;               ///< channel → file offset of its MessageIndex
  std::uint64_t message_index_length = 0;  ///< bytes of the MessageIndex records after the chunk
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

/// Appends little-endian primitives and whole records to a byte buffer.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(std::string_view s);  ///< uint32 length + bytes
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void bytes(std::string_view b) { out_.insert(out_.end(), b.begin(), b.end()); }
  /// Starts a record: opcode and a placeholder length; end_record() fills the length in.
  std::size_t begin_record(Opcode op);
  void end_record(std::size_t start);
  /// Starts a uint32-length-prefixed map or array; end_prefixed() fills the byte length in.
  std::size_t begin_prefixed();
  void end_prefixed(std::size_t start);
  [[nodiscard]] std::size_t size() const { return out_.size(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

// Whole records, appended to `out` (opcode, length, content).
void write_header(std::vector<std::uint8_t>& out, const Header& h);
void write_footer(std::vector<std::uint8_t>& out, const Footer& f);
void write_schema(std::vector<std::uint8_t>& out, const Schema& s);
void write_channel(std::vector<std::uint8_t>& out, const Channel& c);
void write_message(std::vector<std::uint8_t>& out, const MessageView& m);
void write_chunk(std::vector<std::uint8_t>& out, const Chunk& c);
void write_message_index(std::vector<std::uint8_t>& out, const MessageIndex& m);
void write_chunk_index(std::vector<std::uint8_t>& out, const ChunkIndex& c);
void write_statistics(std::vector<std::uint8_t>& out, const Statistics& s);
void write_summary_offset(std::vector<std::uint8_t>& out, const SummaryOffset& s);
void write_data_end(std::vector<std::uint8_t>& out, std::uint32_t data_section_crc);

/// A malformed record content (thrown by ByteReader and the parse_* functions; the reader turns it
/// into its one-line error).
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bounds-checked little-endian reads from a byte range; every read past the end throws FormatError.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str();
  std::span<const std::uint8_t> take(std::uint64_t n);
  std::span<const std::uint8_t> rest() { return take(remaining()); }
  [[nodiscard]] std::uint64_t remaining() const { return in_.size() - pos_; }
  [[nodiscard]] std::size_t position() const { return pos_; }

 private:
  std::uint64_t le(int n);
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
};

// Record contents (what follows opcode and length) → structs; throw FormatError when malformed.
Header parse_header(std::span<const std::uint8_t> content);
Footer parse_footer(std::span<const std::uint8_t> content);
Schema parse_schema(std::span<const std::uint8_t> content);
Channel parse_channel(std::span<const std::uint8_t> content);
MessageView parse_message(std::span<const std::uint8_t> content);
Chunk parse_chunk(std::span<const std::uint8_t> content);
MessageIndex parse_message_index(std::span<const std::uint8_t> content);
ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content);
Statistics parse_statistics(std::span<const std::uint8_t> content);
SummaryOffset parse_summary_offset(std::span<const std::uint8_t> content);
std::uint32_t parse_data_end(std::span<const std::uint8_t> content);

}  // namespace ftwire::mcap
