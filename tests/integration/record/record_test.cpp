/// `ftwire record` over real DDS between real processes (issue #14, item 3): ftwire-sim (real
/// time, wire with gravity, noisy sensor and mocap) → ftwire-sensing → ftwire-shape, the recorder
/// as a child process and this test's own subscribers to the same topics (and to the simulator's
/// truth). ftwire-sensing is SIGKILLed while recording (a dead peer), then the recorder gets
/// SIGINT. Checked: exit 0 and its summary; the file then is a prefix of the file at the end
/// (nothing written is lost); every row reads with the project's reader; rows numbered 0…n−1 with
/// increasing times at the mocap's 100 Hz; every column present from the first row (only occluded
/// markers NaN); no row with a wrench older than 0.5 s (rows stop with sensing, counted); every
/// row's values are exactly those of messages this test received (wire state by seq, marker frame
/// by stamp — the same points, ordered from the base —, arm state by stamp); b against the
/// simulator's truth and the tip marker; shapes with their per-point standard deviation;
/// meta.json complete; `ftwire estimate --backend analytic` reads the file, fails exactly the
/// rows whose wire state is flagged invalid (named), median error bounded; a torn last row is
/// refused by the reader.
#include <gtest/gtest.h>
#include <wire_msgs/msg/ArmStatePubSubTypes.h>
#include <wire_msgs/msg/MarkerSetPubSubTypes.h>
#include <wire_msgs/msg/WireShapePubSubTypes.h>
#include <wire_msgs/msg/WireStatePubSubTypes.h>
#include <wire_msgs/msg/WireTruthPubSubTypes.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "ftwire/dataset/row_layout.hpp"
#include "ftwire/dds/convert.hpp"
#include "ftwire/dds/subscriber.hpp"
#include "ftwire/dds/time.hpp"
#include "ftwire/dds/topics.hpp"
#include "ftwire/estimation/wire_state_flags.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/test/chain_config.hpp"
#include "ftwire/test/csv_table.hpp"
#include "ftwire/test/domains.hpp"
#include "service_harness.hpp"

namespace ftwire::test {
namespace {
using namespace std::chrono_literals;
namespace msg = wire_msgs::msg;

nlohmann::json last_json_line(const std::string& out) {
  std::stringstream ss(out);
  std::string line, last;
  while (std::getline(ss, line))
    if (!line.empty()) last = line;
  return nlohmann::json::parse(last, nullptr, false);
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Row-name helpers: is `name` a point p<k>_x|y|z of the marker polynomial?
bool polynomial_column(const std::string& name) {
  return name.size() >= 4 && name[0] == 'p' && std::isdigit(static_cast<unsigned char>(name[1])) != 0;
}

/// Is `name` a marker column m<k>_? of a marker k ≥ visible?
bool occluded_marker_column(const std::string& name, double visible) {
  if (name.size() < 4 || name[0] != 'm' || std::isdigit(static_cast<unsigned char>(name[1])) == 0)
    return false;
  return std::stod(name.substr(1)) >= visible;
}

// The recorder in a running system: sim → sensing → shape on domain 145, the recorder as a
// child; ftwire-sensing is SIGKILLed mid-recording (a dead peer), then the recorder gets SIGINT.
TEST(Record, RecordsTheBusThroughADeadPeerAndSigintAndEstimateReadsIt) {
  constexpr int kDomain = domain::kRecord;
  const auto t_start = std::chrono::steady_clock::now();
  const std::string cfg = write_config("record", sim_chain_config(kDomain));
  const std::string dir = temp_dir("record-out") + "/rec";

  std::string error;
  auto p = make_participant(kDomain, "record-test", &error);
  ASSERT_TRUE(p) << error;
  std::mutex mu;
  std::map<std::uint64_t, msg::WireState> states;  // by seq
  std::map<std::int64_t, msg::MarkerSet> frames;   // by stamp (ns)
  std::map<std::int64_t, msg::ArmState> arms;      // by stamp (ns)
  std::map<std::uint64_t, msg::WireShape> shapes;  // by source_sequence
  std::map<std::int64_t, msg::WireTruth> truths;   // by stamp (ns): the simulator's truth
  dds::Subscriber<msg::WireStatePubSubType> s1(p, dds::topics::kWireState, dds::Role::kSensorStream,
                                               [&](const msg::WireState& m, const dds::SampleMeta&) {
                                                 std::lock_guard l(mu);
                                                 states[m.seq()] = m;
                                               });
  dds::Subscriber<msg::MarkerSetPubSubType> s2(p, dds::topics::kMarkers, dds::Role::kSensorStream,
                                               [&](const msg::MarkerSet& m, const dds::SampleMeta&) {
                                                 std::lock_guard l(mu);
                                                 frames[dds::from_msg_time(m.header().stamp())] = m;
                                               });
  dds::Subscriber<msg::ArmStatePubSubType> s3(p, dds::topics::kArmState, dds::Role::kSensorStream,
                                              [&](const msg::ArmState& m, const dds::SampleMeta&) {
                                                std::lock_guard l(mu);
                                                arms[dds::from_msg_time(m.header().stamp())] = m;
                                              });
  dds::Subscriber<msg::WireShapePubSubType> s4(p, dds::topics::kShape, dds::Role::kSensorStream,
                                               [&](const msg::WireShape& m, const dds::SampleMeta&) {
                                                 std::lock_guard l(mu);
                                                 shapes[m.source_sequence()] = m;
                                               });
  dds::Subscriber<msg::WireTruthPubSubType> s5(p, dds::topics::kTruth, dds::Role::kSensorStream,
                                               [&](const msg::WireTruth& m, const dds::SampleMeta&) {
                                                 std::lock_guard l(mu);
                                                 truths[dds::from_msg_time(m.header().stamp())] = m;
                                               });
  ChildProcess sim({binary("ftwire-sim"), "--config", cfg});
  auto sensing =
      std::make_unique<ChildProcess>(std::vector<std::string>{binary("ftwire-sensing"), "--config", cfg});
  ChildProcess shape({binary("ftwire-shape"), "--config", cfg});
  auto count = [&](auto& m) {
    std::lock_guard l(mu);
    return m.size();
  };
  ASSERT_TRUE(wait_until(
      [&] { return count(frames) > 5 && count(states) > 5 && count(shapes) > 5 && count(arms) > 5; }, 40s))
      << "the services do not publish\n"
      << sim.stderr_text() << sensing->stderr_text() << shape.stderr_text();

  ChildProcess rec({binary("ftwire"), "record", "--out", dir, "--domain", std::to_string(kDomain)});
  auto rows_now = [&] { return count_lines(file_text(dir + "/samples.csv")) - 1; };
  ASSERT_TRUE(wait_until([&] { return rows_now() > 20; }, 20s)) << rec.stderr_text();
  std::this_thread::sleep_for(3s);
  // A dead peer: ftwire-sensing is killed. What the file holds at that moment stays as it is.
  const std::string before = file_text(dir + "/samples.csv");
  sensing->signal(SIGKILL);
  const std::int64_t killed_ns = dds::now_ns();
  (void)sensing->wait(5s);
  std::this_thread::sleep_for(2s);
  EXPECT_TRUE(rec.running()) << "the recorder stopped with its peer\n" << rec.stderr_text();
  rec.signal(SIGINT);
  const auto rc = rec.wait(10s);
  ASSERT_TRUE(rc.has_value()) << "the recorder did not stop on SIGINT";
  EXPECT_EQ(*rc, 0) << rec.stderr_text();
  const nlohmann::json summary = last_json_line(rec.stdout_text());
  ASSERT_TRUE(summary.is_object()) << rec.stdout_text();

  // Nothing written before the kill is lost: the file then is a prefix of the file now.
  const std::string after = file_text(dir + "/samples.csv");
  const std::size_t before_end = before.rfind('\n') + 1;  // complete lines then
  ASSERT_GT(before_end, 0u);
  EXPECT_EQ(after.compare(0, before_end, before, 0, before_end), 0) << "rows written before the kill changed";
  ASSERT_EQ(after.back(), '\n');

  // Every row parses with the project's reader (estimate, calibrate --from).
  std::vector<sensing::CalibrationRecord> recs;
  ASSERT_EQ(sensing::read_calibration_csv(dir + "/samples.csv", recs), std::nullopt);
  const CsvTable t = read_csv_table(dir + "/samples.csv");
  ASSERT_EQ(t.rows.size(), recs.size());
  const std::size_t n = t.rows.size();
  const auto n_before = static_cast<std::size_t>(count_lines(before.substr(0, before_end)) - 1);
  ASSERT_GT(n_before, 200u) << "3 s of 100 Hz frames before the kill";
  EXPECT_GE(n, n_before);
  EXPECT_EQ(summary["rows"].get<std::size_t>(), n);
  ASSERT_EQ(recs.front().markers.size(), 11u);
  ASSERT_EQ(t.col.size(), dataset::Layout{}.columns());

  std::lock_guard l(mu);
  // The rate: one row per 10 ms marker frame from the first row until the kill, and no row
  // whose wrench is older than 0.5 s (the recorder's gate) after it: rows stop with sensing.
  const double t0 = t.at(0, "t_s");
  std::size_t rows_until_kill = 0;
  double t_last_before = t0;
  for (std::size_t i = 0; i < n; ++i) {
    if (t.at(i, "t_s") > killed_ns * 1e-9 - 0.2) continue;
    ++rows_until_kill;
    t_last_before = std::max(t_last_before, t.at(i, "t_s"));
  }
  const double span = t_last_before - t0;
  ASSERT_GT(span, 2.5) << "rows from 3 s before the kill";
  const double rate = static_cast<double>(rows_until_kill - 1) / span;
  std::printf("[ record ] %zu rows, %zu before the kill, %.2f rows/s over %.2f s; summary %s\n", n, n_before,
              rate, span, summary.dump().c_str());
  EXPECT_GT(rate, 95.0);      // mocap 100 Hz; best-effort streams may lose a few
  EXPECT_LT(rate, 100.01);    // one row per frame, none twice
  std::size_t published = 0;  // frames this test got in the same span
  for (const auto& [stamp, m] : frames)
    if (stamp >= static_cast<std::int64_t>(t0 * 1e9) - 1000 && stamp * 1e-9 <= t_last_before + 1e-6)
      ++published;
  EXPECT_GE(rows_until_kill, published * 97 / 100) << published << " frames seen by the test";
  EXPECT_LE(t.at(n - 1, "t_s"), killed_ns * 1e-9 + 0.6) << "rows with a stale wrench after the kill";
  std::size_t frames_after_kill = 0;  // what this test received meanwhile: a stalled simulator or recorder?
  for (const auto& [stamp, m] : frames) frames_after_kill += stamp > killed_ns ? 1 : 0;
  EXPECT_GT(summary["skipped_stale"].get<std::size_t>(), 100u)
      << "≈ 150 frames after the kill; this test received " << frames_after_kill << " marker frames after it";

  std::size_t state_hits = 0, frame_hits = 0, arm_hits = 0, truth_hits = 0, invalid_rows = 0, full_frames = 0;
  std::size_t unordered_rows = 0;
  std::set<double> invalid_states;  // state_seq of the flagged wire states the rows carry
  double b_err_max = 0.0, q_err_max = 0.0, tip_err_max = 0.0, a_err_sum = 0.0;
  double t_prev = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(t.rows[i].size(), t.col.size()) << "row " << i;
    EXPECT_EQ(t.at(i, "sample"), static_cast<double>(i));
    EXPECT_EQ(recs[i].index, static_cast<std::int64_t>(i));
    const double ts = t.at(i, "t_s");
    if (i > 0) {
      EXPECT_GT(ts, t_prev) << "row " << i;
    }
    t_prev = ts;
    // Every column present: only the markers beyond those visible are NaN (from the first row:
    // the recorder waits for every stream on the bus).
    // A row whose wire state is flagged (sensing's stale heartbeat carries a NaN wrench, and no
    // shape follows it) is recorded as it was on the bus and counted below.
    const double visible = t.at(i, "markers_visible");
    const bool valid_state =
        estimation::wire_flags::is_valid(static_cast<std::uint32_t>(t.at(i, "state_flags")));
    // A frame the marker pipeline could not order (markers_order 0, counted as markers_unordered;
    // e.g. two markers occluded and the rest shuffled) has no polynomial through it.
    const bool unordered = t.at(i, "markers_order") == 0.0;
    if (unordered) ++unordered_rows;
    for (const auto& [name, c] : t.col) {
      if (std::isfinite(t.rows[i][c]) || !valid_state) continue;
      if (unordered && polynomial_column(name)) continue;
      EXPECT_TRUE(occluded_marker_column(name, visible)) << "row " << i << ": " << name << " is NaN";
    }
    if (!valid_state) {
      ++invalid_rows;
      invalid_states.insert(t.at(i, "state_seq"));
    }
    EXPECT_EQ(recs[i].state_flags, static_cast<std::uint32_t>(t.at(i, "state_flags")));
    // The wire state it carries, by seq: the same numbers.
    const auto seq = static_cast<std::uint64_t>(t.at(i, "state_seq"));
    if (auto it = states.find(seq); it != states.end()) {
      ++state_hits;
      const char* names[6] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z"};
      for (std::size_t k = 0; k < 6; ++k) {
        const double got = t.at(i, names[k]), sent = it->second.a()[k];
        EXPECT_TRUE(got == sent || (std::isnan(got) && std::isnan(sent))) << "row " << i << " " << names[k];
      }
      EXPECT_EQ(t.at(i, "state_flags"), it->second.flags());
    }
    EXPECT_LE(ts - t.at(i, "state_t_s"), 0.5) << "row " << i << ": a stale wrench";
    // Its marker frame, by stamp: the same points (ordered from the base by the recorder).
    const auto fit = frames.lower_bound(static_cast<std::int64_t>(ts * 1e9) - 1000);
    if (fit != frames.end() && std::abs(fit->first * 1e-9 - ts) < 1e-6) {
      ++frame_hits;
      const auto& pts = fit->second.markers();
      EXPECT_EQ(visible, static_cast<double>(pts.size()));
      std::size_t finite = 0;
      for (const auto& m : recs[i].markers) {
        if (!m.allFinite()) continue;
        ++finite;
        bool found = false;
        for (const auto& q : pts) found = found || (m.x() == q.x() && m.y() == q.y() && m.z() == q.z());
        EXPECT_TRUE(found) << "row " << i << ": a marker that was not published";
      }
      EXPECT_EQ(finite, pts.size()) << "row " << i;
      // Ordered from the base (markers_order 2), except a frame the pipeline could not order
      // (counted in markers_unordered, checked below), which keeps the order it came in.
      if (!unordered) {
        EXPECT_EQ(t.at(i, "markers_order"), 2.0) << "row " << i;
        double nearest = 1e9;
        for (const auto& q : pts) nearest = std::min(nearest, std::hypot(q.x(), q.y(), q.z()));
        EXPECT_NEAR(recs[i].markers[0].norm(), nearest, 1e-12) << "row " << i;
      }
    }
    // The arm state: the message of its stamp, and the simulator's truth of that instant (the
    // sim publishes both with one stamp): b within the mocap's noise (σ = 0.2 mm).
    const double arm_t = t.at(i, "arm_t_s");
    const auto ait = arms.lower_bound(static_cast<std::int64_t>(arm_t * 1e9) - 1000);
    if (ait != arms.end() && std::abs(ait->first * 1e-9 - arm_t) < 1e-6) {
      ++arm_hits;
      EXPECT_EQ(t.at(i, "b_x"), ait->second.b().position().x());
      EXPECT_EQ(t.at(i, "second_qw"), ait->second.second_world().orientation().w());
    }
    const geometry::Vec3 b(t.at(i, "b_x"), t.at(i, "b_y"), t.at(i, "b_z"));
    const Eigen::Quaterniond bq(t.at(i, "b_qw"), t.at(i, "b_qx"), t.at(i, "b_qy"), t.at(i, "b_qz"));
    const auto tit = truths.lower_bound(static_cast<std::int64_t>(arm_t * 1e9) - 1000);
    if (tit != truths.end() && std::abs(tit->first * 1e-9 - arm_t) < 1e-6) {
      ++truth_hits;
      const auto& tb = tit->second.b();
      b_err_max = std::max(
          b_err_max, (b - geometry::Vec3(tb.position().x(), tb.position().y(), tb.position().z())).norm());
      const Eigen::Quaterniond tq(tb.orientation().w(), tb.orientation().x(), tb.orientation().y(),
                                  tb.orientation().z());
      q_err_max = std::max(q_err_max, bq.angularDistance(tq));
      geometry::Vec6 ta;
      for (int k = 0; k < 6; ++k) ta(k) = tit->second.a()[static_cast<std::size_t>(k)];
      a_err_sum += (recs[i].raw - ta).tail<3>().norm();
    }
    // The tip marker (arc fraction 1) is b's origin, seen by the mocap.
    if (visible == 11.0) {
      ++full_frames;
      tip_err_max = std::max(tip_err_max, (recs[i].markers[10] - b).norm());
    }
    // Shapes with their per-point standard deviation.
    const auto sit = shapes.find(static_cast<std::uint64_t>(t.at(i, "shape_seq")));
    if (sit != shapes.end()) {
      EXPECT_EQ(t.at(i, "s50_y"), sit->second.points()[50].y());
      ASSERT_EQ(sit->second.point_std().size(), sit->second.points().size());
      EXPECT_EQ(t.at(i, "s50_std"), sit->second.point_std()[50]);
    }
    if (!valid_state) continue;  // counted in invalid_rows
    EXPECT_EQ(t.at(i, "s0_x"), 0.0);
    EXPECT_GT(t.at(i, "s99_std"), t.at(i, "s10_std")) << "row " << i;  // surer near the base
  }
  std::printf(
      "[ record ] hits: state %zu, frame %zu, arm %zu, truth %zu of %zu rows; |b - truth| max %.3g m, "
      "angle %.3g rad; |m10 - b| max %.3g m over %zu frames; mean |f - f_true| %.3g N; %zu invalid\n",
      state_hits, frame_hits, arm_hits, truth_hits, n, b_err_max, q_err_max, tip_err_max, full_frames,
      truth_hits > 0 ? a_err_sum / static_cast<double>(truth_hits) : 0.0, invalid_rows);
  EXPECT_GE(state_hits, n * 95 / 100);
  EXPECT_GE(frame_hits, n * 95 / 100);
  EXPECT_GE(arm_hits, n * 90 / 100);
  ASSERT_GE(truth_hits, n * 90 / 100);
  EXPECT_LT(b_err_max, 2e-4);  // the sim's ArmState is its truth; the bound is one mocap σ
  EXPECT_LT(q_err_max, 1e-3);
  ASSERT_GT(full_frames, n / 2);
  EXPECT_LT(tip_err_max, 1.5e-3);  // mocap noise σ = 0.2 mm per axis: |e| < 1.5 mm is > 6 σ
  // Flagged wire states are rare (spikes 10⁻⁴ per sample, a stale heartbeat under load); counted
  // by state, not by row: the last state before the kill is repeated by every row of the 0.5 s
  // after it (seen: one flagged state in 51 rows).
  EXPECT_LE(invalid_states.size(), std::max<std::size_t>(2, n / 100)) << invalid_rows << " rows";
  // Every unordered row is one of the frames the recorder counted as unordered, and they are rare.
  EXPECT_LE(unordered_rows, summary["markers_unordered"].get<std::size_t>());
  EXPECT_LE(unordered_rows, n / 50);

  // meta.json: complete, counts, the uncalibrated sensing output.
  std::ifstream mf(dir + "/meta.json");
  const auto meta = nlohmann::json::parse(mf, nullptr, false);
  ASSERT_TRUE(meta.is_object());
  EXPECT_EQ(meta["complete"], true);
  EXPECT_EQ(meta["rows"].get<std::size_t>(), n);
  EXPECT_EQ(meta["source"]["domain"], kDomain);
  EXPECT_EQ(meta["source"]["stopped_by"], "signal");
  EXPECT_EQ(meta["wrench_calibrated"], false);
  EXPECT_EQ(meta["skipped"]["stale_wire_state"], summary["skipped_stale"]);
  EXPECT_FALSE(meta["ftwire_version"].get<std::string>().empty());

  // `ftwire estimate` reads the recording as is: the only failed samples are those whose wire
  // state the sensing pipeline flagged invalid, each named with its reason.
  ChildProcess est({binary("ftwire"), "estimate", "--from", dir + "/samples.csv", "--backend", "analytic",
                    "--wire", "nitinol-3mm-820"});
  const auto erc = est.wait(60s);
  ASSERT_TRUE(erc.has_value());
  EXPECT_EQ(*erc, 0) << est.stderr_text();
  const nlohmann::json ej = last_json_line(est.stdout_text());
  ASSERT_TRUE(ej.is_object()) << est.stdout_text();
  std::printf("[ record ] estimate: %s\n", ej.dump().c_str());
  EXPECT_EQ(ej["samples"].get<std::size_t>(), n);
  EXPECT_EQ(ej["failed"].get<std::size_t>(), invalid_rows) << est.stderr_text();
  const std::string est_err = est.stderr_text();
  std::size_t named = 0;
  for (std::size_t pos = 0; (pos = est_err.find("flagged invalid", pos)) != std::string::npos; ++pos) ++named;
  EXPECT_EQ(named, invalid_rows) << est_err;
  // The gravity-free rod on the uncalibrated wrench of a 3 mm Nitinol wire under its weight:
  // ≈ 33 mm measured (the loaded rod gives 32 mm: the sensor's bias and cross-talk dominate). A
  // wrench in the sensor frame gives ≈ 150 mm, markers 10 % off in scale ≈ 54 mm.
  ASSERT_TRUE(ej["median_mm"].is_number());
  EXPECT_GT(ej["median_mm"].get<double>(), 1.0);
  EXPECT_LT(ej["median_mm"].get<double>(), 45.0);

  // A torn last row (the recorder killed inside its write): the reader refuses the file, naming
  // it, wherever the cut falls in the row.
  const std::string torn_dir = temp_dir("record-torn");
  const std::size_t last_row = after.rfind('\n', after.size() - 2) + 1;
  for (const std::size_t cut : {after.size() - 1, last_row + (after.size() - last_row) / 2, last_row + 3}) {
    { std::ofstream(torn_dir + "/samples.csv", std::ios::binary | std::ios::trunc) << after.substr(0, cut); }
    std::vector<sensing::CalibrationRecord> torn;
    const auto e = sensing::read_calibration_csv(torn_dir + "/samples.csv", torn);
    ASSERT_TRUE(e.has_value()) << "cut at " << cut;
    EXPECT_NE(e->find("line " + std::to_string(n + 1)), std::string::npos) << *e;
    EXPECT_NE(e->find("torn"), std::string::npos) << *e;
  }

  EXPECT_EQ(shape.terminate(), 0) << shape.stderr_text();
  EXPECT_EQ(sim.terminate(), 0) << sim.stderr_text();
  const double test_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::printf("[ record ] %.1f s\n", test_s);
}

TEST(Record, BadInputIsOneLineAndAQuietDomainGivesAnEmptyCompleteRecording) {
  const std::string base = temp_dir("record-cli");
  const std::string dom = std::to_string(domain::kRecordCli);
  auto one_line = [](const std::string& s) { return count_lines(s) == 1; };
  {
    const auto [rc, err] = run_to_exit({binary("ftwire"), "record", "--domain", dom});
    EXPECT_EQ(rc, 2) << err;
    EXPECT_TRUE(one_line(err)) << err;
  }
  for (const auto& bad : std::vector<std::vector<std::string>>{
           {"--trigger", "sometimes"}, {"--markers", "0"}, {"--poly-points", "1"}, {"--duration", "-1"}}) {
    std::vector<std::string> argv{binary("ftwire"), "record", "--domain", dom, "--out", base + "/bad"};
    argv.insert(argv.end(), bad.begin(), bad.end());
    const auto [rc, err] = run_to_exit(argv);
    EXPECT_EQ(rc, 2) << bad[0] << ": " << err;
    EXPECT_TRUE(one_line(err)) << err;
  }
  // Nobody on the domain: header only, complete meta, exit 0.
  const std::string dir = base + "/quiet";
  const auto [rc, err] =
      run_to_exit({binary("ftwire"), "record", "--out", dir, "--duration", "1", "--domain", dom});
  EXPECT_EQ(rc, 0) << err;
  std::vector<sensing::CalibrationRecord> recs;
  EXPECT_EQ(sensing::read_calibration_csv(dir + "/samples.csv", recs), std::nullopt);
  EXPECT_TRUE(recs.empty());
  std::ifstream mf(dir + "/meta.json");
  const auto meta = nlohmann::json::parse(mf, nullptr, false);
  EXPECT_EQ(meta["rows"], 0);
  EXPECT_EQ(meta["source"]["stopped_by"], "duration");
  // Never overwritten.
  const auto [rc2, err2] =
      run_to_exit({binary("ftwire"), "record", "--out", dir, "--duration", "1", "--domain", dom});
  EXPECT_EQ(rc2, 2) << err2;
  EXPECT_NE(err2.find("exists"), std::string::npos) << err2;
}

}  // namespace
}  // namespace ftwire::test
