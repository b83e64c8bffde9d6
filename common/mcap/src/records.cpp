#include "ftwire/mcap/records.hpp"

#include <array>
#include <cstdio>

namespace ftwire::mcap {

std::string opcode_name(std::uint8_t op) {
  static constexpr std::array<const char*, 16> kNames = {
      nullptr,    "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  if (op > 0 && op < kNames.size()) return kNames[op];
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x", op);
  return buf;
}

// ------------------------------------------------------------------ writing

void ByteWriter::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  bytes(s);
}

std::size_t ByteWriter::begin_record(Opcode op) {
  u8(static_cast<std::uint8_t>(op));
  const std::size_t start = out_.size();
  u64(0);
  return start;
}

void ByteWriter::end_record(std::size_t start) {
  const std::uint64_t len = out_.size() - start - 8;
  for (int i = 0; i < 8; ++i) out_[start + i] = static_cast<std::uint8_t>(len >> (8 * i));
}

std::size_t ByteWriter::begin_prefixed() {
  const std::size_t start = out_.size();
  u32(0);
  return start;
}

void ByteWriter::end_prefixed(std::size_t start) {
  const auto len = static_cast<std::uint32_t>(out_.size() - start - 4);
  for (int i = 0; i < 4; ++i) out_[start + i] = static_cast<std::uint8_t>(len >> (8 * i));
}

void write_header(std::vector<std::uint8_t>& out, const Header& h) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kHeader);
  w.str(h.profile);
  w.str(h.library);
  w.end_record(r);
}

void write_footer(std::vector<std::uint8_t>& out, const Footer& f) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kFooter);
  w.u64(f.summary_start);
  w.u64(f.summary_offset_start);
  w.u32(f.summary_crc);
  w.end_record(r);
}

void write_schema(std::vector<std::uint8_t>& out, const Schema& s) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kSchema);
  w.u16(s.id);
  w.str(s.name);
  w.str(s.encoding);
  w.str(s.data);  // uint32-length-prefixed bytes
  w.end_record(r);
}

void write_channel(std::vector<std::uint8_t>& out, const Channel& c) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str(c.message_encoding);
  const auto m = w.begin_prefixed();
  for (const auto& [k, v] : c.metadata) {
    w.str(k);
    w.str(v);
  }
  w.end_prefixed(m);
  w.end_record(r);
}

void write_message(std::vector<std::uint8_t>& out, const MessageView& m) {
  ByteWriter w(out);
  w.u8(static_cast<std::uint8_t>(Opcode::kMessage));
  w.u64(2 + 4 + 8 + 8 + m.data.size());
  w.u16(m.channel_id);
  w.u32(m.sequence);
  w.u64(m.log_time);
  w.u64(m.publish_time);
  w.bytes(m.data);
}

void write_chunk(std::vector<std::uint8_t>& out, const Chunk& c) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kChunk);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.uncompressed_size);
  w.u32(c.uncompressed_crc);
  w.str(c.compression);
  w.u64(c.records.size());
  w.bytes(c.records);
  w.end_record(r);
}

void write_message_index(std::vector<std::uint8_t>& out, const MessageIndex& m) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kMessageIndex);
  w.u16(m.channel_id);
  const auto a = w.begin_prefixed();
  for (const auto& [t, off] : m.records) {
    w.u64(t);
    w.u64(off);
  }
  w.end_prefixed(a);
  w.end_record(r);
}

void write_chunk_index(std::vector<std::uint8_t>& out, const ChunkIndex& c) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kChunkIndex);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  const auto m = w.begin_prefixed();
  for (const auto& [ch, off] : c.message_index_offsets) {
    w.u16(ch);
    w.u64(off);
  }
  w.end_prefixed(m);
  w.u64(c.message_index_length);
  w.str(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
  w.end_record(r);
}

void write_statistics(std::vector<std::uint8_t>& out, const Statistics& s) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kStatistics);
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time);
  w.u64(s.message_end_time);
  const auto m = w.begin_prefixed();
  for (const auto& [ch, n] : s.channel_message_counts) {
    w.u16(ch);
    w.u64(n);
  }
  w.end_prefixed(m);
  w.end_record(r);
}

void write_summary_offset(std::vector<std::uint8_t>& out, const SummaryOffset& s) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kSummaryOffset);
  w.u8(s.group_opcode);
  w.u64(s.group_start);
  w.u64(s.group_length);
  w.end_record(r);
}

void write_data_end(std::vector<std::uint8_t>& out, std::uint32_t data_section_crc) {
  ByteWriter w(out);
  const auto r = w.begin_record(Opcode::kDataEnd);
  w.u32(data_section_crc);
  w.end_record(r);
}

// ------------------------------------------------------------------ reading

std::uint64_t ByteReader::le(int n) {
  if (remaining() < static_cast<std::uint64_t>(n))
    throw FormatError("needs " + std::to_string(n) + " more bytes at content byte " + std::to_string(pos_) +
                      ", has " + std::to_string(remaining()));
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(in_[pos_ + i]) << (8 * i);
  pos_ += static_cast<std::size_t>(n);
  return v;
}

std::span<const std::uint8_t> ByteReader::take(std::uint64_t n) {
  if (remaining() < n)
    throw FormatError("a field of " + std::to_string(n) + " bytes at content byte " + std::to_string(pos_) +
                      " runs past the record's end (" + std::to_string(remaining()) + " left)");
  auto s = in_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return s;
}

std::string ByteReader::str() {
  const auto n = u32();
  const auto b = take(n);
  return {b.begin(), b.end()};
}

namespace {
// A map or array: its uint32 byte length, then a reader over exactly those bytes.
ByteReader prefixed(ByteReader& r) { return ByteReader(r.take(r.u32())); }
}  // namespace

Header parse_header(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Header h;
  h.profile = r.str();
  h.library = r.str();
  return h;
}

Footer parse_footer(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Footer f;
  f.summary_start = r.u64();
  f.summary_offset_start = r.u64();
  f.summary_crc = r.u32();
  return f;
}

Schema parse_schema(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Schema s;
  s.id = r.u16();
  s.name = r.str();
  s.encoding = r.str();
  s.data = r.str();
  return s;
}

Channel parse_channel(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.str();
  c.message_encoding = r.str();
  ByteReader m = prefixed(r);
  while (m.remaining() > 0) {
    std::string k = m.str();
    c.metadata[k] = m.str();
  }
  return c;
}

MessageView parse_message(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  MessageView m;
  m.channel_id = r.u16();
  m.sequence = r.u32();
  m.log_time = r.u64();
  m.publish_time = r.u64();
  m.data = r.rest();
  return m;
}

Chunk parse_chunk(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Chunk c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.uncompressed_size = r.u64();
  c.uncompressed_crc = r.u32();
  c.compression = r.str();
  c.records = r.take(r.u64());
  return c;
}

MessageIndex parse_message_index(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  MessageIndex m;
  m.channel_id = r.u16();
  ByteReader a = prefixed(r);
  while (a.remaining() > 0) {
    const auto t = a.u64();
    m.records.emplace_back(t, a.u64());
  }
  return m;
}

ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  ChunkIndex c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  ByteReader m = prefixed(r);
  while (m.remaining() > 0) {
    const auto ch = m.u16();
    c.message_index_offsets[ch] = m.u64();
  }
  c.message_index_length = r.u64();
  c.compression = r.str();
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return c;
}

Statistics parse_statistics(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  Statistics s;
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  ByteReader m = prefixed(r);
  while (m.remaining() > 0) {
    const auto ch = m.u16();
    s.channel_message_counts[ch] = m.u64();
  }
  return s;
}

SummaryOffset parse_summary_offset(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  SummaryOffset s;
  s.group_opcode = r.u8();
  s.group_start = r.u64();
  s.group_length = r.u64();
  return s;
}

std::uint32_t parse_data_end(std::span<const std::uint8_t> content) {
  ByteReader r(content);
  return r.u32();
}

}  // namespace ftwire::mcap
