#include "ftwire/mcap/writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "ftwire/mcap/crc32.hpp"
#include "ftwire/text/one_line.hpp"

namespace ftwire::mcap {

Writer::~Writer() { (void)close(); }

std::optional<std::string> Writer::open(const std::string& path, const WriterOptions& options) {
  if (fd_ >= 0) return "writer already open";
  options_ = options;
  path_ = path;
  error_.clear();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) return text::one_line(path) + ": " + std::strerror(errno);
  std::vector<std::uint8_t> head(kMagic.begin(), kMagic.end());
  write_header(head, {options.profile, options.library});
  return emit(head, true);
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                                 const std::string& data) {
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  write_schema(pending_, s);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  write_channel(pending_, c);
  channels_.push_back(std::move(c));
  stats_.channel_message_counts[channels_.back().id] = 0;
  return channels_.back().id;
}

std::optional<std::string> Writer::write(std::uint16_t channel_id, std::uint32_t sequence,
                                         std::uint64_t log_time, std::uint64_t publish_time,
                                         std::span<const std::uint8_t> data) {
  if (!error_.empty()) return error_;
  if (fd_ < 0) return "writer not open";
  if (channel_id >= channels_.size()) return "unknown channel id " + std::to_string(channel_id);
  if (!pending_.empty() && chunk_messages_ == 0) {  // new schemas/channels go before the chunk using them
    if (auto e = emit(pending_, true)) return e;
  } else if (!pending_.empty()) {
    if (auto e = close_chunk()) return e;
    if (auto e = emit(pending_, true)) return e;
  }
  auto& index = chunk_index_[channel_id];
  index.channel_id = channel_id;
  index.records.emplace_back(log_time, chunk_records_.size());
  write_message(chunk_records_, {channel_id, sequence, log_time, publish_time, data});
  if (chunk_messages_ == 0) {
    chunk_start_time_ = log_time;
    chunk_end_time_ = log_time;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time);
  chunk_end_time_ = std::max(chunk_end_time_, log_time);
  ++chunk_messages_;
  if (stats_.message_count == 0) {
    stats_.message_start_time = log_time;
    stats_.message_end_time = log_time;
  }
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  if (chunk_records_.size() >= options_.chunk_size) return close_chunk();
  return std::nullopt;
}

std::optional<std::string> Writer::close_chunk() {
  if (chunk_messages_ == 0) return std::nullopt;
  compress(options_.compression, chunk_records_, compressed_, options_.zstd_level);
  ChunkIndex ci;
  ci.message_start_time = chunk_start_time_;
  ci.message_end_time = chunk_end_time_;
  ci.chunk_start_offset = file_offset_;
  ci.compression = std::string(compression_name(options_.compression));
  ci.compressed_size = compressed_.size();
  ci.uncompressed_size = chunk_records_.size();
  scratch_.clear();
  write_chunk(scratch_, {chunk_start_time_, chunk_end_time_, chunk_records_.size(), crc32(chunk_records_),
                         ci.compression, compressed_});
  ci.chunk_length = scratch_.size();
  const std::size_t index_start = scratch_.size();
  for (const auto& [ch, index] : chunk_index_) {
    ci.message_index_offsets[ch] = file_offset_ + scratch_.size();
    write_message_index(scratch_, index);
  }
  ci.message_index_length = scratch_.size() - index_start;
  chunk_records_.clear();
  chunk_index_.clear();
  chunk_messages_ = 0;
  ++stats_.chunk_count;
  chunk_indexes_.push_back(std::move(ci));
  return emit(scratch_, true);
}

std::optional<std::string> Writer::flush() {
  if (!error_.empty()) return error_;
  if (fd_ < 0) return std::nullopt;
  if (auto e = close_chunk()) return e;
  if (!pending_.empty()) return emit(pending_, true);
  return std::nullopt;
}

std::optional<std::string> Writer::emit(std::vector<std::uint8_t>& bytes, bool in_data_section) {
  if (in_data_section) data_crc_ = crc32_update(data_crc_, bytes);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = text::one_line(path_) + ": write failed: " + std::strerror(errno);
      return error_;
    }
    done += static_cast<std::size_t>(n);
  }
  file_offset_ += bytes.size();
  bytes.clear();
  return std::nullopt;
}

std::optional<std::string> Writer::close() {
  if (fd_ < 0) return std::nullopt;
  std::optional<std::string> err = flush();
  if (!err) {
    std::vector<std::uint8_t> out;
    write_data_end(out, data_crc_);
    err = emit(out, false);
  }
  if (!err) {
    // Summary: one group per record kind, each located by a SummaryOffset.
    const std::uint64_t summary_start = file_offset_;
    std::vector<std::uint8_t> summary;
    std::vector<SummaryOffset> offsets;
    auto group = [&](Opcode op, auto&& write_all) {
      const std::size_t start = summary.size();
      write_all();
      if (summary.size() > start)
        offsets.push_back({static_cast<std::uint8_t>(op), summary_start + start, summary.size() - start});
    };
    group(Opcode::kSchema, [&] {
      for (const auto& s : schemas_) write_schema(summary, s);
    });
    group(Opcode::kChannel, [&] {
      for (const auto& c : channels_) write_channel(summary, c);
    });
    stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
    stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
    group(Opcode::kStatistics, [&] { write_statistics(summary, stats_); });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& c : chunk_indexes_) write_chunk_index(summary, c);
    });
    const std::uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& o : offsets) write_summary_offset(summary, o);
    // Footer: its CRC covers the summary and the footer up to (not including) the CRC field.
    write_footer(summary, {summary_start, summary_offset_start, 0});
    const std::uint32_t crc = crc32(std::span<const std::uint8_t>(summary).first(summary.size() - 4));
    for (int i = 0; i < 4; ++i)
      summary[summary.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
    summary.insert(summary.end(), kMagic.begin(), kMagic.end());
    err = emit(summary, false);
  }
  if (::close(fd_) != 0 && !err) err = text::one_line(path_) + ": close failed: " + std::strerror(errno);
  fd_ = -1;
  return err;
}

}  // namespace ftwire::mcap
