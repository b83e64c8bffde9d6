#include "ftwire/mcap/reader.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <span>

#include "ftwire/mcap/compression.hpp"
#include "ftwire/mcap/crc32.hpp"
#include "ftwire/text/one_line.hpp"

namespace ftwire::mcap {
namespace {

using Bytes = std::span<const std::uint8_t>;

/// A defect at a byte offset of the file.
struct Defect {
  std::uint64_t offset;
  std::string what;
};

std::string hex32(std::uint32_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s = "0x00000000";
  for (int i = 0; i < 8; ++i) s[9 - static_cast<std::size_t>(i)] = kDigits[(v >> (4 * i)) & 0xFU];
  return s;
}

/// One record of a run of records (the data section, a chunk's records, the summary).
struct RawRecord {
  std::uint8_t op;
  std::uint64_t offset;  // of the opcode, relative to the run's base
  Bytes content;
};

/// Splits `run` into records; a record whose length runs past the end is a Defect.
class RecordWalker {
 public:
  RecordWalker(Bytes run, std::uint64_t base, const char* where) : run_(run), base_(base), where_(where) {}
  std::optional<RawRecord> next() {
    if (pos_ == run_.size()) return std::nullopt;
    if (run_.size() - pos_ < 9)
      throw Defect{base_ + pos_, std::string("truncated record header in ") + where_ + " (" +
                                     std::to_string(run_.size() - pos_) + " of 9 bytes)"};
    const std::uint8_t op = run_[pos_];
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i)
      len |= static_cast<std::uint64_t>(run_[pos_ + 1 + static_cast<std::size_t>(i)]) << (8 * i);
    const std::uint64_t left = run_.size() - pos_ - 9;
    if (len > left)
      throw Defect{base_ + pos_, opcode_name(op) + " record in " + where_ + " declares " +
                                     std::to_string(len) + " bytes, only " + std::to_string(left) +
                                     " follow (truncated?)"};
    RawRecord r{op, base_ + pos_, run_.subspan(pos_ + 9, static_cast<std::size_t>(len))};
    pos_ += 9 + static_cast<std::size_t>(len);
    return r;
  }
  [[nodiscard]] std::uint64_t position() const { return base_ + pos_; }

 private:
  Bytes run_;
  std::uint64_t base_;
  const char* where_;
  std::size_t pos_ = 0;
};

template <class F>
auto parse_at(const RawRecord& r, F&& parse) {
  try {
    return parse(r.content);
  } catch (const FormatError& e) {
    throw Defect{r.offset, "malformed " + opcode_name(r.op) + " record: " + e.what()};
  }
}

class Parser {
 public:
  Parser(const std::vector<std::uint8_t>& bytes, Recording& rec) : file_(bytes), rec_(rec) {}

  void run() {
    const std::uint64_t n = file_.size();
    const std::uint64_t m = kMagic.size();
    if (n < m || !is_magic(0)) throw Defect{0, "not an MCAP file (no \\x89MCAP0\\r\\n magic at the start)"};
    data_section();
    // A complete file: Footer (9 + 20 bytes) and the closing magic.
    if (n < 2 * m + 29 || !is_magic(n - m))
      throw Defect{n, "no closing magic (the file is truncated or was not closed)"};
    const std::uint64_t footer_at = n - m - 29;
    if (file_[footer_at] != static_cast<std::uint8_t>(Opcode::kFooter))
      throw Defect{footer_at, "no Footer record before the closing magic"};
    const Footer f = parse_footer(Bytes(file_).subspan(footer_at + 9, 20));
    if (data_end_ > footer_at) throw Defect{data_end_, "data section overlaps the Footer"};
    if (f.summary_start != 0) summary(f, footer_at);
  }

 private:
  [[nodiscard]] bool is_magic(std::uint64_t at) const {
    for (std::size_t i = 0; i < kMagic.size(); ++i)
      if (file_[static_cast<std::size_t>(at) + i] != static_cast<std::uint8_t>(kMagic[i])) return false;
    return true;
  }

  void data_section() {
    RecordWalker walk(Bytes(file_).subspan(kMagic.size()), kMagic.size(), "the data section");
    bool header = false;
    while (auto r = walk.next()) {
      if (!header) {
        if (r->op != static_cast<std::uint8_t>(Opcode::kHeader))
          throw Defect{r->offset, "first record is " + opcode_name(r->op) + ", not Header"};
        rec_.header = parse_at(*r, parse_header);
        header = true;
        continue;
      }
      if (r->op == static_cast<std::uint8_t>(Opcode::kDataEnd)) {
        const std::uint32_t stored = parse_at(*r, parse_data_end);
        const std::uint32_t computed = crc32(Bytes(file_).first(static_cast<std::size_t>(r->offset)));
        if (stored != 0 && stored != computed)
          throw Defect{r->offset, "data section CRC mismatch (DataEnd says " + hex32(stored) +
                                      ", bytes give " + hex32(computed) + ")"};
        data_end_ = walk.position();
        return;
      }
      if (r->op == static_cast<std::uint8_t>(Opcode::kFooter)) {  // no DataEnd: allowed by older writers
        data_end_ = r->offset;
        return;
      }
      record(*r, false);
    }
    throw Defect{walk.position(),
                 header ? "no DataEnd or Footer record (the file is truncated or was not closed)"
                        : "no Header record"};
  }

  void record(const RawRecord& r, bool in_chunk) {
    switch (static_cast<Opcode>(r.op)) {
      case Opcode::kSchema: {
        Schema s = parse_at(r, parse_schema);
        if (s.id == 0) throw Defect{r.offset, "Schema with id 0 (reserved)"};
        check_same(r, rec_.schemas, s.id, s, "Schema");
        break;
      }
      case Opcode::kChannel: {
        Channel c = parse_at(r, parse_channel);
        if (c.schema_id != 0 && rec_.schemas.count(c.schema_id) == 0)
          throw Defect{r.offset, "Channel " + std::to_string(c.id) + " (" + text::one_line(c.topic) +
                                     ") uses schema " + std::to_string(c.schema_id) +
                                     ", not defined before it"};
        check_same(r, rec_.channels, c.id, c, "Channel");
        break;
      }
      case Opcode::kMessage: {
        const MessageView m = parse_at(r, parse_message);
        if (rec_.channels.count(m.channel_id) == 0)
          throw Defect{r.offset,
                       "Message on channel " + std::to_string(m.channel_id) + ", not defined before it"};
        rec_.messages.push_back(
            {m.channel_id, m.sequence, m.log_time, m.publish_time, {m.data.begin(), m.data.end()}});
        break;
      }
      case Opcode::kChunk:
        if (in_chunk) throw Defect{r.offset, "Chunk inside a chunk"};
        chunk(r);
        break;
      case Opcode::kHeader:
      case Opcode::kFooter:
      case Opcode::kDataEnd:
        throw Defect{r.offset, "unexpected " + opcode_name(r.op) + " record"};
      default:  // indexes, attachments, metadata, statistics, unknown opcodes: skipped (spec: readers ignore
                // unknown ones)
        if (in_chunk && r.op >= static_cast<std::uint8_t>(Opcode::kMessageIndex) &&
            r.op <= static_cast<std::uint8_t>(Opcode::kDataEnd))
          throw Defect{r.offset, opcode_name(r.op) + " record inside a chunk"};
        break;
    }
  }

  template <class M, class T>
  void check_same(const RawRecord& r, M& map, std::uint16_t id, const T& value, const char* kind) {
    auto [it, inserted] = map.try_emplace(id, value);
    if (!inserted && !same(it->second, value))
      throw Defect{r.offset, std::string(kind) + " " + std::to_string(id) + " redefined differently"};
  }
  static bool same(const Schema& a, const Schema& b) {
    return a.name == b.name && a.encoding == b.encoding && a.data == b.data;
  }
  static bool same(const Channel& a, const Channel& b) {
    return a.schema_id == b.schema_id && a.topic == b.topic && a.message_encoding == b.message_encoding &&
           a.metadata == b.metadata;
  }

  void chunk(const RawRecord& r) {
    const Chunk c = parse_at(r, parse_chunk);
    std::vector<std::uint8_t> records;
    if (auto e = decompress(c.compression, c.records, c.uncompressed_size, records))
      throw Defect{r.offset, "Chunk: " + *e};
    if (c.uncompressed_crc != 0) {
      const std::uint32_t computed = crc32(records);
      if (computed != c.uncompressed_crc)
        throw Defect{r.offset, "Chunk CRC mismatch (stored " + hex32(c.uncompressed_crc) + ", records give " +
                                   hex32(computed) + ")"};
    }
    ++rec_.chunks;
    // Offsets inside a chunk are reported as the chunk's offset (its records are not in the file as such).
    RecordWalker walk(records, 0, "a chunk");
    try {
      while (auto inner = walk.next()) {
        RawRecord at_chunk = *inner;
        at_chunk.offset = r.offset;
        record(at_chunk, true);
      }
    } catch (Defect& d) {
      d.offset = r.offset;
      d.what = "in the Chunk: " + d.what;
      throw;
    }
  }

  void summary(const Footer& f, std::uint64_t footer_at) {
    if (f.summary_start < data_end_ || f.summary_start > footer_at)
      throw Defect{footer_at,
                   "Footer's summary_start " + std::to_string(f.summary_start) + " is outside the summary"};
    if (f.summary_crc != 0) {
      const std::uint32_t computed =
          crc32(Bytes(file_).subspan(static_cast<std::size_t>(f.summary_start),
                                     static_cast<std::size_t>(footer_at + 9 + 16 - f.summary_start)));
      if (computed != f.summary_crc)
        throw Defect{footer_at, "summary CRC mismatch (Footer says " + hex32(f.summary_crc) +
                                    ", bytes give " + hex32(computed) + ")"};
    }
    RecordWalker walk(Bytes(file_).subspan(static_cast<std::size_t>(f.summary_start),
                                           static_cast<std::size_t>(footer_at - f.summary_start)),
                      f.summary_start, "the summary");
    while (auto r = walk.next()) {
      switch (static_cast<Opcode>(r->op)) {
        case Opcode::kSchema:
        case Opcode::kChannel:
          record(*r, false);
          break;
        case Opcode::kStatistics:
          rec_.statistics = parse_at(*r, parse_statistics);
          break;
        case Opcode::kChunkIndex: {
          ChunkIndex ci = parse_at(*r, parse_chunk_index);
          if (ci.chunk_start_offset + ci.chunk_length > data_end_ || ci.chunk_length < 9 ||
              file_[static_cast<std::size_t>(ci.chunk_start_offset)] !=
                  static_cast<std::uint8_t>(Opcode::kChunk))
            throw Defect{r->offset, "ChunkIndex points at byte " + std::to_string(ci.chunk_start_offset) +
                                        ", where no Chunk is"};
          rec_.chunk_indexes.push_back(std::move(ci));
          break;
        }
        case Opcode::kMessage:
        case Opcode::kChunk:
        case Opcode::kHeader:
        case Opcode::kDataEnd:
          throw Defect{r->offset, opcode_name(r->op) + " record in the summary"};
        default:
          break;
      }
    }
    if (rec_.statistics) check_statistics(f.summary_start);
  }

  void check_statistics(std::uint64_t at) {
    const Statistics& s = *rec_.statistics;
    if (s.message_count != rec_.messages.size())
      throw Defect{at, "Statistics count " + std::to_string(s.message_count) +
                           " messages, the data section holds " + std::to_string(rec_.messages.size())};
    std::map<std::uint16_t, std::uint64_t> counts;
    for (const auto& m : rec_.messages) ++counts[m.channel_id];
    for (const auto& [ch, n] : s.channel_message_counts) {
      const auto it = counts.find(ch);
      if ((it == counts.end() ? 0 : it->second) != n)
        throw Defect{at, "Statistics count " + std::to_string(n) + " messages on channel " +
                             std::to_string(ch) + ", the data section holds " +
                             std::to_string(it == counts.end() ? 0 : it->second)};
    }
    if (s.chunk_count != rec_.chunks)
      throw Defect{at, "Statistics count " + std::to_string(s.chunk_count) +
                           " chunks, the data section holds " + std::to_string(rec_.chunks)};
  }

  const std::vector<std::uint8_t>& file_;
  Recording& rec_;
  std::uint64_t data_end_ = 0;
};

}  // namespace

std::optional<Recording> read_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                    std::string& error) {
  Recording rec;
  try {
    Parser(bytes, rec).run();
  } catch (const Defect& d) {
    error = text::one_line(name) + ": byte " + std::to_string(d.offset) + ": " + d.what;
    return std::nullopt;
  } catch (const std::bad_alloc&) {
    error = text::one_line(name) + ": out of memory while reading";
    return std::nullopt;
  }
  error.clear();
  return rec;
}

std::optional<Recording> read_file(const std::string& path, std::string& error) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    error = text::one_line(path) +
            (std::filesystem::exists(path, ec) ? ": not a regular file" : ": no such file");
    return std::nullopt;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = text::one_line(path) + ": cannot open";
    return std::nullopt;
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) {
    error = text::one_line(path) + ": read error";
    return std::nullopt;
  }
  return read_bytes(bytes, path, error);
}

}  // namespace ftwire::mcap
