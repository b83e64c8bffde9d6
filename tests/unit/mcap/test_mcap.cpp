/// The MCAP writer and reader of common/mcap: a round trip through a file (schemas, channels,
/// messages, statistics, chunk indexes), chunking and zstd, the record layout of the spec checked
/// byte by byte where it is fixed, and bad files — truncated at every length, a flipped byte in
/// a chunk, in the summary, in the data section — each refused with one line, never a crash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "ftwire/mcap/crc32.hpp"
#include "ftwire/mcap/reader.hpp"
#include "ftwire/mcap/writer.hpp"

namespace ftwire::mcap {
namespace {

std::string temp_path(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("ftwire-mcap-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto p = dir / name;
  std::filesystem::remove(p);
  return p.string();
}

std::vector<std::uint8_t> slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<std::uint8_t> payload(std::size_t i) {
  std::vector<std::uint8_t> p(40 + i % 17);
  for (std::size_t k = 0; k < p.size(); ++k) p[k] = static_cast<std::uint8_t>((i * 31 + k * 7) & 0xFF);
  return p;
}

struct Written {
  std::string path;
  std::size_t messages;
};

/// Two channels, n messages alternating, small chunks so there are several.
Written write_sample(const std::string& name, Compression c, std::size_t n = 500, std::size_t chunk = 4096) {
  Written w{temp_path(name), n};
  Writer wr;
  WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk;
  o.library = "ftwire-test";
  EXPECT_EQ(wr.open(w.path, o), std::nullopt);
  const auto s1 = wr.add_schema("pkg/msg/A", "ros2msg", "float64 x\n");
  const auto c0 = wr.add_channel(s1, "/a", "cdr", {{"offered_qos_profiles", "- depth: 1\n"}});
  const auto s2 = wr.add_schema("pkg/msg/B", "ros2msg", "string s\n");
  const auto c1 = wr.add_channel(s2, "/b", "cdr");
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = payload(i);
    EXPECT_EQ(wr.write(i % 3 == 0 ? c1 : c0, static_cast<std::uint32_t>(i),
                       1'000'000'000ULL + i * 1'000'000ULL, 999'000'000ULL + i * 1'000'000ULL, p),
              std::nullopt);
  }
  EXPECT_EQ(wr.close(), std::nullopt);
  return w;
}

TEST(Mcap, Crc32IsZlibs) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()}), 0xCBF43926U);
  const std::string a = "12345", b = "6789";
  EXPECT_EQ(crc32_update(crc32({reinterpret_cast<const std::uint8_t*>(a.data()), a.size()}),
                         {reinterpret_cast<const std::uint8_t*>(b.data()), b.size()}),
            0xCBF43926U);
  EXPECT_EQ(crc32({}), 0U);
}

TEST(Mcap, RoundTripZstd) {
  const auto w = write_sample("zstd.mcap", Compression::kZstd);
  std::string err;
  const auto rec = read_file(w.path, err);
  ASSERT_TRUE(rec) << err;
  EXPECT_EQ(rec->header.profile, "ros2");
  EXPECT_EQ(rec->header.library, "ftwire-test");
  ASSERT_EQ(rec->schemas.size(), 2u);
  EXPECT_EQ(rec->schemas.at(1).name, "pkg/msg/A");
  EXPECT_EQ(rec->schemas.at(2).data, "string s\n");
  ASSERT_EQ(rec->channels.size(), 2u);
  EXPECT_EQ(rec->channels.at(0).topic, "/a");
  EXPECT_EQ(rec->channels.at(0).metadata.at("offered_qos_profiles"), "- depth: 1\n");
  EXPECT_EQ(rec->channels.at(1).schema_id, 2);
  ASSERT_EQ(rec->messages.size(), w.messages);
  for (std::size_t i = 0; i < w.messages; ++i) {
    const auto& m = rec->messages[i];
    EXPECT_EQ(m.channel_id, i % 3 == 0 ? 1 : 0);
    EXPECT_EQ(m.sequence, i);
    EXPECT_EQ(m.log_time, 1'000'000'000ULL + i * 1'000'000ULL);
    EXPECT_EQ(m.publish_time, 999'000'000ULL + i * 1'000'000ULL);
    EXPECT_EQ(m.data, payload(i)) << i;
  }
  ASSERT_TRUE(rec->statistics);
  EXPECT_EQ(rec->statistics->message_count, w.messages);
  EXPECT_EQ(rec->statistics->channel_message_counts.at(1), (w.messages + 2) / 3);
  EXPECT_EQ(rec->statistics->message_start_time, 1'000'000'000ULL);
  EXPECT_EQ(rec->statistics->message_end_time, 1'000'000'000ULL + (w.messages - 1) * 1'000'000ULL);
  EXPECT_GT(rec->chunks, 3u);
  EXPECT_EQ(rec->chunk_indexes.size(), rec->chunks);
  for (const auto& ci : rec->chunk_indexes) {
    EXPECT_EQ(ci.compression, "zstd");
    EXPECT_LT(ci.compressed_size, ci.uncompressed_size);
  }
}

TEST(Mcap, ZstdChunksAreSmallerThanUncompressed) {
  const auto z = write_sample("z.mcap", Compression::kZstd);
  const auto n = write_sample("n.mcap", Compression::kNone);
  std::string err;
  const auto rn = read_file(n.path, err);
  ASSERT_TRUE(rn) << err;
  EXPECT_EQ(rn->messages.size(), n.messages);
  for (const auto& ci : rn->chunk_indexes) {
    EXPECT_EQ(ci.compression, "");
  }
  EXPECT_LT(std::filesystem::file_size(z.path) * 2, std::filesystem::file_size(n.path));
}

TEST(Mcap, LayoutFollowsTheSpec) {
  const auto w = write_sample("layout.mcap", Compression::kNone, 10);
  const auto b = slurp(w.path);
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(std::string(b.begin(), b.begin() + 8), std::string(kMagic));
  EXPECT_EQ(std::string(b.end() - 8, b.end()), std::string(kMagic));
  EXPECT_EQ(b[8], 0x01);  // Header right after the magic
  // Footer: opcode 0x02, length 20, 37 bytes before the end.
  const std::size_t f = b.size() - 8 - 29;
  EXPECT_EQ(b[f], 0x02);
  EXPECT_EQ(b[f + 1], 20);
  ByteReader r(std::span<const std::uint8_t>(b).subspan(f + 9, 20));
  const std::uint64_t summary_start = r.u64();
  const std::uint64_t offsets_start = r.u64();
  const std::uint32_t crc = r.u32();
  EXPECT_EQ(crc, crc32(std::span<const std::uint8_t>(b).subspan(summary_start, f + 9 + 16 - summary_start)));
  // DataEnd just before the summary, its CRC over everything before it.
  const std::size_t de = summary_start - 13;
  EXPECT_EQ(b[de], 0x0F);
  ByteReader d(std::span<const std::uint8_t>(b).subspan(de + 9, 4));
  EXPECT_EQ(d.u32(), crc32(std::span<const std::uint8_t>(b).first(de)));
  // The summary offsets name the Schema, Channel, Statistics and ChunkIndex groups.
  std::vector<std::uint8_t> groups;
  for (std::size_t p = offsets_start; p < f; p += 9 + 17) {
    EXPECT_EQ(b[p], 0x0E);
    groups.push_back(b[p + 9]);
  }
  EXPECT_EQ(groups, (std::vector<std::uint8_t>{0x03, 0x04, 0x0B, 0x08}));
}

TEST(Mcap, FlushPutsChunksOnDiskBeforeClose) {
  const std::string path = temp_path("flush.mcap");
  Writer wr;
  ASSERT_EQ(wr.open(path), std::nullopt);
  const auto ch = wr.add_channel(wr.add_schema("pkg/msg/A", "ros2msg", "float64 x\n"), "/a", "cdr");
  const auto p = payload(1);
  ASSERT_EQ(wr.write(ch, 0, 1, 1, p), std::nullopt);
  const auto before = std::filesystem::file_size(path);
  ASSERT_EQ(wr.flush(), std::nullopt);
  EXPECT_GT(std::filesystem::file_size(path), before + p.size() / 2);
  EXPECT_EQ(wr.open_chunk_messages(), 0u);
  // Not closed: the reader says so in one line.
  std::string err;
  EXPECT_FALSE(read_file(path, err));
  EXPECT_NE(err.find("truncated or was not closed"), std::string::npos) << err;
  ASSERT_EQ(wr.close(), std::nullopt);
  EXPECT_TRUE(read_file(path, err)) << err;
}

TEST(Mcap, RefusesAnExistingFileAndAnUnknownChannel) {
  const auto w = write_sample("exists.mcap", Compression::kZstd, 3);
  Writer wr;
  const auto e = wr.open(w.path);
  ASSERT_TRUE(e);
  EXPECT_NE(e->find("exists"), std::string::npos) << *e;
  Writer ok;
  ASSERT_EQ(ok.open(temp_path("unknown-channel.mcap")), std::nullopt);
  EXPECT_TRUE(ok.write(3, 0, 0, 0, {}));
}

void expect_one_line_error(const std::vector<std::uint8_t>& bytes, const std::string& what,
                           const std::string& must_contain = "") {
  std::string err;
  const auto rec = read_bytes(bytes, "f.mcap", err);
  EXPECT_FALSE(rec) << what;
  EXPECT_FALSE(err.empty()) << what;
  EXPECT_EQ(err.find('\n'), std::string::npos) << what << ": " << err;
  EXPECT_EQ(err.rfind("f.mcap: ", 0), 0u) << what << ": " << err;
  if (!must_contain.empty()) {
    EXPECT_NE(err.find(must_contain), std::string::npos) << what << ": " << err;
  }
}

TEST(Mcap, EveryTruncationIsOneLineError) {
  const auto w = write_sample("trunc.mcap", Compression::kZstd, 60, 1024);
  const auto b = slurp(w.path);
  for (std::size_t n = 0; n < b.size(); ++n)
    expect_one_line_error(std::vector<std::uint8_t>(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n)),
                          "truncated to " + std::to_string(n));
  std::string err;
  EXPECT_TRUE(read_bytes(b, "f.mcap", err)) << err;
}

TEST(Mcap, CrcMismatchesAreDetected) {
  const auto w = write_sample("crc.mcap", Compression::kNone, 30, 1 << 20);
  const auto b = slurp(w.path);
  std::string err;
  const auto rec = read_bytes(b, "f.mcap", err);
  ASSERT_TRUE(rec) << err;
  ASSERT_EQ(rec->chunk_indexes.size(), 1u);
  const auto& ci = rec->chunk_indexes[0];
  // A byte of a message payload inside the (uncompressed) chunk: the chunk CRC.
  auto bad = b;
  bad[ci.chunk_start_offset + ci.chunk_length - 5] ^= 0x40;
  expect_one_line_error(bad, "chunk byte", "Chunk CRC mismatch");
  // The same byte with the chunk CRC zeroed (not computed): the data section CRC still sees it.
  bad = b;
  bad[ci.chunk_start_offset + ci.chunk_length - 5] ^= 0x40;
  const std::size_t crc_at = ci.chunk_start_offset + 9 + 24;
  for (int i = 0; i < 4; ++i) bad[crc_at + static_cast<std::size_t>(i)] = 0;
  expect_one_line_error(bad, "chunk byte, no chunk CRC", "data section CRC mismatch");
  // A byte of the summary (a schema name's last letter): the summary CRC.
  bad = b;
  const std::size_t footer = b.size() - 8 - 29;
  ByteReader r(std::span<const std::uint8_t>(b).subspan(footer + 9, 8));
  const auto summary_start = r.u64();
  bad[summary_start + 9 + 2 + 4 + 8] ^= 0x01;
  expect_one_line_error(bad, "summary byte", "summary CRC mismatch");
}

TEST(Mcap, CorruptZstdAndMalformedRecordsAreOneLine) {
  const auto w = write_sample("zcorrupt.mcap", Compression::kZstd, 40, 1 << 20);
  const auto b = slurp(w.path);
  std::string err;
  const auto rec = read_bytes(b, "f.mcap", err);
  ASSERT_TRUE(rec) << err;
  const auto& ci = rec->chunk_indexes.at(0);
  auto bad = b;
  bad[ci.chunk_start_offset + ci.chunk_length - 3] ^= 0xFF;  // inside the zstd frame
  expect_one_line_error(bad, "zstd byte");
  // A chunk declaring an absurd size.
  bad = b;
  bad[ci.chunk_start_offset + 9 + 16 + 7] = 0x7F;
  expect_one_line_error(bad, "huge chunk");
  // Not MCAP at all.
  const std::string csv = "sample,t_s\n0,0.1\n";
  expect_one_line_error({csv.begin(), csv.end()}, "csv", "not an MCAP file");
  expect_one_line_error({}, "empty", "not an MCAP file");
  // A record length beyond the file.
  bad = b;
  bad[8 + 1 + 7] = 0x40;  // Header's length
  expect_one_line_error(bad, "header length", "truncated");
}

TEST(Mcap, RandomByteFlipsNeverCrash) {
  const auto w = write_sample("fuzz.mcap", Compression::kZstd, 80, 1024);
  const auto b = slurp(w.path);
  std::mt19937 rng(7);
  int refused = 0;
  for (int k = 0; k < 3000; ++k) {
    auto bad = b;
    const int flips = 1 + static_cast<int>(rng() % 3);
    for (int f = 0; f < flips; ++f) bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
    std::string err;
    if (!read_bytes(bad, "f.mcap", err)) {
      ++refused;
      EXPECT_EQ(err.find('\n'), std::string::npos) << err;
    }
  }
  // Every byte is covered by a CRC or a structural check except a few (e.g. a Message's log time
  // inside a chunk is covered by the chunk CRC; unused map padding does not exist): nearly all refused.
  EXPECT_GT(refused, 2900);
}

TEST(Mcap, MissingFileAndDirectoryAreOneLine) {
  std::string err;
  EXPECT_FALSE(read_file("/nonexistent/x.mcap", err));
  EXPECT_EQ(err, "/nonexistent/x.mcap: no such file");
  EXPECT_FALSE(read_file(std::filesystem::temp_directory_path().string(), err));
  EXPECT_NE(err.find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace ftwire::mcap
