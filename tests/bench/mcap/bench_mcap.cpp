/// Cost of the MCAP recorder per message, single thread: one WireState (rt/wire/ft, 1 kHz) or one
/// raw WrenchStamped (rt/wire/ft_raw, 1 kHz) serialised to CDR by its Fast DDS PubSubType and
/// appended by ftwire::mcap::Writer (1 MiB chunks, zstd level 1 or none, CRC-32, indexes,
/// write(2) to a file in /tmp when a chunk closes). Reported: time per message and MB/s of CDR
/// bytes in; at 1 kHz the recorder's CPU share is (time per message) × 1000 /s.
/// Argument: 0 WireState, 1 WrenchStamped; 2nd: 1 zstd, 0 uncompressed.
#include <benchmark/benchmark.h>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <geometry_msgs/msg/WrenchStampedPubSubTypes.h>
#include <unistd.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <filesystem>

#include "ftwire/mcap/ros2msg.hpp"
#include "ftwire/mcap/writer.hpp"

namespace {

using namespace ftwire;

template <class PST>
std::vector<std::uint8_t> cdr(const typename PST::type& m) {
  PST pst;
  auto* p = const_cast<typename PST::type*>(&m);  // NOLINT(cppcoreguidelines-pro-type-const-cast)
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pst.getSerializedSizeProvider(p)());
  pst.serialize(p, &payload);
  return {payload.data, payload.data + payload.length};
}

template <class PST>
void fill(typename PST::type& m, std::uint64_t i);

template <>
void fill<wire_msgs::msg::WireStatePubSubType>(wire_msgs::msg::WireState& m, std::uint64_t i) {
  m.header().stamp().sec(static_cast<std::int32_t>(1'700'000'000 + i / 1000));
  m.header().stamp().nanosec(static_cast<std::uint32_t>((i % 1000) * 1'000'000));
  m.header().frame_id("base_wire");
  for (std::size_t k = 0; k < 6; ++k)
    m.a()[k] = 0.1 * static_cast<double>(k + 1) + 1e-4 * std::sin(0.01 * static_cast<double>(i + k));
  m.source("sim");
  m.flags(16);
  m.seq(i);
  m.raw_stamp(m.header().stamp());
}

template <>
void fill<geometry_msgs::msg::WrenchStampedPubSubType>(geometry_msgs::msg::WrenchStamped& m,
                                                       std::uint64_t i) {
  m.header().stamp().sec(static_cast<std::int32_t>(1'700'000'000 + i / 1000));
  m.header().stamp().nanosec(static_cast<std::uint32_t>((i % 1000) * 1'000'000));
  m.header().frame_id("ft_sensor");
  const double s = std::sin(0.01 * static_cast<double>(i));
  m.wrench().force().x(-1.5 + 0.01 * s);
  m.wrench().force().y(-4.1 + 0.02 * s);
  m.wrench().force().z(-15.7 + 0.03 * s);
  m.wrench().torque().x(0.5 + 0.001 * s);
  m.wrench().torque().y(2.5 - 0.002 * s);
  m.wrench().torque().z(-0.18 + 0.003 * s);
}

template <class PST>
void run(benchmark::State& st) {
  const bool zstd = st.range(0) != 0;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("ftwire-bench-mcap-" + std::to_string(::getpid()) + ".mcap"))
          .string();
  std::filesystem::remove(path);
  mcap::Writer w;
  mcap::WriterOptions o;
  o.compression = zstd ? mcap::Compression::kZstd : mcap::Compression::kNone;
  if (auto e = w.open(path, o)) {
    st.SkipWithError(e->c_str());
    return;
  }
  const std::string type = std::is_same_v<PST, wire_msgs::msg::WireStatePubSubType>
                               ? "wire_msgs/msg/WireState"
                               : "geometry_msgs/msg/WrenchStamped";
  const auto ch = w.add_channel(
      w.add_schema(type, "ros2msg", mcap::project_messages().schema(type).value_or("")), "/wire/ft", "cdr");
  typename PST::type m;
  std::uint64_t i = 0, bytes = 0;
  for (auto _ : st) {
    fill<PST>(m, i);
    const auto data = cdr<PST>(m);
    const std::uint64_t t = 1'700'000'000'000'000'000ULL + i * 1'000'000ULL;
    if (auto e = w.write(ch, static_cast<std::uint32_t>(i), t, t, data)) {
      st.SkipWithError(e->c_str());
      break;
    }
    bytes += data.size();
    ++i;
  }
  (void)w.close();
  st.SetBytesProcessed(static_cast<std::int64_t>(bytes));
  st.SetItemsProcessed(static_cast<std::int64_t>(i));
  st.counters["file_bytes_per_msg"] = static_cast<double>(std::filesystem::file_size(path)) /
                                      static_cast<double>(std::max<std::uint64_t>(i, 1));
  std::filesystem::remove(path);
}

void BM_McapWireState(benchmark::State& st) { run<wire_msgs::msg::WireStatePubSubType>(st); }
void BM_McapWrench(benchmark::State& st) { run<geometry_msgs::msg::WrenchStampedPubSubType>(st); }

BENCHMARK(BM_McapWireState)->Arg(1)->Arg(0);
BENCHMARK(BM_McapWrench)->Arg(1)->Arg(0);

}  // namespace

BENCHMARK_MAIN();
