/// `ftwire record --mcap` and `ftwire replay` over real DDS between real processes (issue #18,
/// item 3). ftwire-sim (real time, wire with gravity, noisy sensor and mocap) → ftwire-sensing →
/// ftwire-shape on one domain, the recorder a child process stopped by SIGINT. Checked:
/// - the file with readers ftwire did not write (check_mcap.js: @mcap/core's indexed and stream
///   readers, Foxglove's ros2msg parser and CDR decoder): profile, rosidl schema names, cdr,
///   offered QoS, per-channel message counts equal to the recorder's summary and to the
///   summary's Statistics, every message decoded;
/// - replay: a fresh ftwire-shape on another domain gets the recorded WireState stream (source
///   "replay", same seq) and the latched parameters from `ftwire replay --topic …`; its shapes,
///   matched by source_sequence, reproduce the recorded shapes within 1 µm;
/// - bad input: not an MCAP file, a truncated recording, an unknown topic, an existing --mcap
///   file → one line, exit 2; a recorder with no peers stopped by SIGTERM leaves a valid file.
#include <gtest/gtest.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/mcap/reader.hpp"
#include "ftwire/test/chain_config.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace msg = wire_msgs::msg;
using nlohmann::json;

const std::string kNpmDir = FTWIRE_MCAP_TEST_NPM_DIR;

json last_json_line(const std::string& out) {
  std::stringstream ss(out);
  std::string line, last;
  while (std::getline(ss, line))
    if (!line.empty()) last = line;
  return json::parse(last, nullptr, false);
}

std::string npm_missing() {
  std::ifstream in(kNpmDir + "/npm.stamp");
  std::string line;
  if (!in || !std::getline(in, line)) return "no npm stamp in " + kNpmDir + " (build mcap_test_npm)";
  return line == "ok" ? "" : line;
}

template <class PST>
bool decode(const mcap::Message& m, typename PST::type& out) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.data.size()));
  std::memcpy(payload.data, m.data.data(), m.data.size());
  payload.length = static_cast<std::uint32_t>(m.data.size());
  PST pst;
  return pst.deserialize(&payload, &out);
}

std::uint16_t channel_of(const mcap::Recording& r, const std::string& topic) {
  for (const auto& [id, c] : r.channels)
    if (c.topic == topic) return id;
  ADD_FAILURE() << "no channel " << topic;
  return 0xFFFF;
}

TEST(McapRecord, RecordsTheBusReadsWithMcapCoreAndReplayReproducesTheShapes) {
  const std::string dir = temp_dir("mcap-record");
  const std::string file = dir + "/run.mcap";
  const std::string cfg = write_config("mcap-record", sim_chain_config(domain::kMcapRecord));
  auto sim = std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-sim"), "--config", cfg});
  auto sensing =
      std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-sensing"), "--config", cfg});
  auto shape =
      std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-shape"), "--config", cfg});

  std::string error;
  {  // The services run: shapes come.
    auto p0 = make_participant(domain::kMcapRecord, "mcap-test-record", &error);
    ASSERT_TRUE(p0) << error;
    dds::Subscriber<msg::WireShapePubSubType> s0(p0, dds::topics::kShape, dds::Role::kSensorStream);
    ASSERT_TRUE(s0.wait_for_count(10, 60s))
        << "the services do not publish shapes\n"
        << sim->stderr_text() << sensing->stderr_text() << shape->stderr_text();
  }
  ChildProcess rec(
      {binary("ftwire"), "record", "--mcap", file, "--domain", std::to_string(domain::kMcapRecord)});
  ASSERT_TRUE(wait_until([&] { return fs::exists(file); }, 20s)) << rec.stderr_text();
  std::this_thread::sleep_for(6s);
  ASSERT_TRUE(rec.running()) << rec.stderr_text();
  rec.signal(SIGINT);
  const auto rc = rec.wait(10s);
  ASSERT_TRUE(rc.has_value()) << "the recorder did not stop on SIGINT";
  EXPECT_EQ(*rc, 0) << rec.stderr_text();
  const json summary = last_json_line(rec.stdout_text());
  ASSERT_TRUE(summary.is_object()) << rec.stdout_text();
  sim.reset();  // nothing else publishes on the record domain from here on
  sensing.reset();
  shape.reset();

  // The project's reader.
  const auto r = mcap::read_file(file, error);
  ASSERT_TRUE(r) << error;
  std::map<std::string, std::uint64_t> counts;
  for (const auto& m : r->messages) ++counts[r->channels.at(m.channel_id).topic];
  EXPECT_EQ(summary["mcap_messages"].get<std::size_t>(), r->messages.size());
  EXPECT_EQ(counts["/wire/ft"], summary["wire_states"].get<std::uint64_t>());
  EXPECT_EQ(counts["/wire/shape"], summary["shapes"].get<std::uint64_t>());
  EXPECT_EQ(counts["/wire/markers"], summary["marker_frames"].get<std::uint64_t>());
  ASSERT_GT(counts["/wire/ft"], 50u);
  ASSERT_GT(counts["/wire/shape"], 20u);

  // A reader we did not write.
  if (const auto why = npm_missing(); !why.empty()) {
    ADD_FAILURE() << "MCAP check with @mcap/core not run: " << why;
  } else {
    ChildProcess node({"/usr/bin/node", FTWIRE_MCAP_CHECK_JS, file},
                      {"NODE_PATH=" + kNpmDir + "/node_modules"});
    const auto nrc = node.wait(60s);
    ASSERT_TRUE(nrc.has_value()) << "check_mcap.js did not finish";
    const json j = last_json_line(node.stdout_text());
    ASSERT_TRUE(j.is_object()) << node.stdout_text() << node.stderr_text();
    ASSERT_EQ(*nrc, 0) << j.dump();
    EXPECT_EQ(j["profile"], "ros2");
    EXPECT_TRUE(j["streamComplete"].get<bool>());
    EXPECT_TRUE(j["ordered"].get<bool>());
    const std::map<std::string, std::string> types = {
        {"/wire/ft", "wire_msgs/msg/WireState"},       {"/wire/ft_raw", "geometry_msgs/msg/WrenchStamped"},
        {"/wire/arm_state", "wire_msgs/msg/ArmState"}, {"/wire/markers", "wire_msgs/msg/MarkerSet"},
        {"/wire/shape", "wire_msgs/msg/WireShape"},    {"/wire/params", "wire_msgs/msg/WireParams"}};
    ASSERT_EQ(j["channels"].size(), types.size()) << j.dump();
    for (const auto& [topic, type] : types) {
      const json& c = j["channels"][topic];
      ASSERT_TRUE(c.is_object()) << topic;
      EXPECT_EQ(c["schema"], type) << topic;
      EXPECT_EQ(c["schemaEncoding"], "ros2msg") << topic;
      EXPECT_EQ(c["messageEncoding"], "cdr") << topic;
      EXPECT_EQ(c["metadata"], json::array({"offered_qos_profiles"})) << topic;
      EXPECT_EQ(c["indexed"].get<std::uint64_t>(), counts[topic]) << topic;
      EXPECT_EQ(c["streamed"].get<std::uint64_t>(), counts[topic]) << topic;
      EXPECT_EQ(j["statistics"]["channelMessageCounts"][topic].get<std::uint64_t>(), counts[topic]) << topic;
      EXPECT_EQ(c["decodeFailures"].get<int>(), 0) << topic << ": " << c.value("decodeError", "");
    }
    // Decoded by Foxglove's CDR reader: the same values as the project's.
    msg::WireState first;
    const auto ft = channel_of(*r, "/wire/ft");
    for (const auto& m : r->messages)
      if (m.channel_id == ft) {
        ASSERT_TRUE(decode<msg::WireStatePubSubType>(m, first));
        break;
      }
    const json& jf = j["channels"]["/wire/ft"]["first"];
    EXPECT_EQ(jf["source"], "sim");
    EXPECT_EQ(jf["seq"].get<std::uint64_t>(), first.seq());
    for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(jf["a"][k].get<double>(), first.a()[k]);
  }

  // Replay into a fresh ftwire-shape on its own domain.
  std::map<std::uint64_t, msg::WireShape> recorded;  // by source_sequence
  const auto shape_ch = channel_of(*r, "/wire/shape");
  for (const auto& m : r->messages) {
    if (m.channel_id != shape_ch) continue;
    msg::WireShape s;
    ASSERT_TRUE(decode<msg::WireShapePubSubType>(m, s));
    recorded[s.source_sequence()] = s;
  }
  const std::string cfg2 = write_config("mcap-replay", sim_chain_config(domain::kMcapReplay));
  ChildProcess shape2({binary("ftwire-shape"), "--config", cfg2});
  auto p = make_participant(domain::kMcapReplay, "mcap-test", &error);
  ASSERT_TRUE(p) << error;
  std::mutex mu;
  std::map<std::uint64_t, msg::WireShape> replayed;
  std::size_t states = 0, replay_source = 0;
  dds::Subscriber<msg::WireShapePubSubType> shapes(p, dds::topics::kShape, dds::Role::kSensorStream,
                                                   [&](const msg::WireShape& m, const dds::SampleMeta&) {
                                                     std::lock_guard l(mu);
                                                     replayed[m.source_sequence()] = m;
                                                   });
  dds::Subscriber<msg::WireStatePubSubType> ws(p, dds::topics::kWireState, dds::Role::kSensorStream,
                                               [&](const msg::WireState& m, const dds::SampleMeta&) {
                                                 std::lock_guard l(mu);
                                                 ++states;
                                                 replay_source += m.source() == "replay" ? 1 : 0;
                                               });
  ASSERT_TRUE(shapes.wait_for_writers(1, 20s)) << "ftwire-shape did not start\n" << shape2.stderr_text();
  std::this_thread::sleep_for(1s);
  ChildProcess replay({binary("ftwire"), "replay", file, "--domain", std::to_string(domain::kMcapReplay),
                       "--topic", "/wire/ft", "--topic", "/wire/params", "--rate", "1"});
  const auto rrc = replay.wait(60s);
  ASSERT_TRUE(rrc.has_value()) << "replay did not finish";
  EXPECT_EQ(*rrc, 0) << replay.stderr_text();
  const json rj = last_json_line(replay.stdout_text());
  ASSERT_TRUE(rj.is_object()) << replay.stdout_text() << replay.stderr_text();
  EXPECT_EQ(rj["published"]["/wire/ft"].get<std::uint64_t>(), counts["/wire/ft"]);
  EXPECT_EQ(rj["failed"].get<int>(), 0);
  std::this_thread::sleep_for(1s);

  std::lock_guard l(mu);
  // (This reader may lose some of a burst — best effort, keep-last 8 —; ftwire-shape's shapes below
  // say whether the stream arrived.)
  EXPECT_GT(states, counts["/wire/ft"] / 4) << "the replayed wire states did not arrive";
  EXPECT_EQ(replay_source, states) << "WireState not republished with source 'replay'";
  std::size_t matched = 0;
  double worst = 0.0;
  for (const auto& [seq, rs] : replayed) {
    const auto it = recorded.find(seq);
    if (it == recorded.end()) continue;
    ++matched;
    ASSERT_EQ(rs.points().size(), it->second.points().size());
    for (std::size_t k = 0; k < rs.points().size(); ++k) {
      const auto& a = rs.points()[k];
      const auto& b = it->second.points()[k];
      worst = std::max(worst, std::hypot(a.x() - b.x(), a.y() - b.y(), a.z() - b.z()));
    }
  }
  std::printf(
      "replay: %zu shapes recorded, %zu replayed, %zu matched by source_sequence, worst point %.3g m\n",
      recorded.size(), replayed.size(), matched, worst);
  EXPECT_GT(matched, recorded.size() / 2) << "too few replayed shapes match recorded ones";
  EXPECT_LT(worst, 1e-6) << "replayed shapes differ from the recorded ones";
}

TEST(McapRecord, BadInputIsOneLineExit2AndSigtermLeavesAValidFile) {
  const std::string dir = temp_dir("mcap-cli");
  const std::string dom = std::to_string(domain::kMcapCli);
  auto one_line_exit2 = [](const std::vector<std::string>& argv, const std::string& must) {
    const auto [rc, err] = run_to_exit(argv);
    EXPECT_EQ(rc, 2) << argv[1] << " " << argv[2] << ": " << err;
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find(must), std::string::npos) << err;
  };
  // A recorder with no peers, stopped by SIGTERM: a complete, empty recording.
  const std::string empty = dir + "/empty.mcap";
  {
    ChildProcess rec({binary("ftwire"), "record", "--mcap", empty, "--domain", dom});
    ASSERT_TRUE(wait_until([&] { return fs::exists(empty); }, 20s)) << rec.stderr_text();
    std::this_thread::sleep_for(500ms);
    rec.signal(SIGTERM);
    const auto rc = rec.wait(10s);
    ASSERT_TRUE(rc.has_value());
    EXPECT_EQ(*rc, 0) << rec.stderr_text();
  }
  std::string error;
  const auto r = mcap::read_file(empty, error);
  ASSERT_TRUE(r) << error;
  EXPECT_EQ(r->messages.size(), 0u);
  EXPECT_EQ(r->channels.size(), 6u);
  ASSERT_TRUE(r->statistics);

  one_line_exit2({binary("ftwire"), "record", "--mcap", empty, "--domain", dom}, "exists");
  const std::string csv = dir + "/not.mcap";
  std::ofstream(csv) << "sample,t_s\n0,0\n";
  one_line_exit2({binary("ftwire"), "replay", csv, "--domain", dom}, "not an MCAP file");
  one_line_exit2({binary("ftwire"), "replay", dir + "/missing.mcap", "--domain", dom}, "no such file");
  one_line_exit2({binary("ftwire"), "replay", empty, "--domain", dom, "--topic", "/wire/nope"}, "/wire/nope");
  one_line_exit2({binary("ftwire"), "replay", empty, "--domain", dom, "--rate", "0"}, "--rate");
  // Truncated: the last 20 bytes gone.
  const std::string cut = dir + "/cut.mcap";
  {
    std::ifstream in(empty, std::ios::binary);
    std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(cut, std::ios::binary) << b.substr(0, b.size() - 20);
  }
  one_line_exit2({binary("ftwire"), "replay", cut, "--domain", dom}, "cut.mcap");
}

}  // namespace
}  // namespace ftwire::test
