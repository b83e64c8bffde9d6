/// The recording layout (dataset/row_layout.hpp), the row assembly from bus samples, the CSV
/// writer read back by the project's reader (sensing::read_calibration_csv, what `ftwire
/// estimate` and `ftwire calibrate --from` use), torn last rows, and meta.json.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ftwire/dataset/csv_writer.hpp"
#include "ftwire/dataset/meta.hpp"
#include "ftwire/dataset/row_assembler.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"

namespace ftwire::dataset {
namespace {

std::string fresh_dir(const std::string& tag) {
  const auto d =
      std::filesystem::temp_directory_path() / ("ftwire-dataset-" + tag + "-" + std::to_string(::getpid()) +
                                                "-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(d);
  return d.string();
}

/// A bent 0.82 m wire: 401 centreline points and 11 markers at t = k L / 10 (base wire frame).
struct Curve {
  std::vector<Vec3> truth;
  std::vector<Vec3> markers;
};
Curve curve() {
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  rod::ForwardOptions o;
  o.points = 401;
  o.stability = false;
  o.self_intersection = false;
  o.jacobian = false;
  const auto r =
      rod::forward(p, rod::denormalise(p, (Vec6() << 0.1, 2.0, 0.5, -3.0, 1.0, 1.5).finished()), o);
  EXPECT_TRUE(r.ok) << r.error;
  Curve c;
  c.truth = r.points;
  for (int k = 0; k <= 10; ++k) c.markers.push_back(r.points[static_cast<std::size_t>(40 * k)]);
  return c;
}

TEST(DatasetLayout, HeaderNamesSitAtTheirOffsets) {
  Layout l;
  l.markers = 7;
  l.poly_points = 5;
  l.shape_points = 4;
  l.extra = {"true_tau_x", "extra2"};
  const auto h = l.header();
  ASSERT_EQ(h.size(), l.columns());
  EXPECT_EQ(h[Layout::kSample], "sample");
  EXPECT_EQ(h[Layout::kTime], "t_s");
  EXPECT_EQ(h[Layout::kWrench], "tau_x");
  EXPECT_EQ(h[Layout::kWrench + 5], "f_z");
  EXPECT_EQ(h[Layout::kStateFlags], "state_flags");
  EXPECT_EQ(h[Layout::kRaw], "raw_tau_x");
  EXPECT_EQ(h[Layout::kRaw + 6], "raw_t_s");
  EXPECT_EQ(h[Layout::kMarkersVisible], "markers_visible");
  EXPECT_EQ(h[Layout::kMarkersOrder], "markers_order");
  EXPECT_EQ(h[Layout::kMarkers], "m0_x");
  EXPECT_EQ(h[Layout::kMarkers + 3 * 6 + 2], "m6_z");
  EXPECT_EQ(h[l.poly_offset()], "p0_x");
  EXPECT_EQ(h[l.poly_offset() + 14], "p4_z");
  EXPECT_EQ(h[l.arm_offset()], "b_x");
  EXPECT_EQ(h[l.arm_offset() + 7], "base_x");
  EXPECT_EQ(h[l.arm_offset() + 14], "second_x");
  EXPECT_EQ(h[l.arm_offset() + 21], "arm_moving");
  EXPECT_EQ(h[l.shape_offset()], "shape_stable");
  EXPECT_EQ(h[l.shape_offset() + 3], "s0_x");
  EXPECT_EQ(h[l.shape_offset() + 3 + 12], "s0_std");
  EXPECT_EQ(h[l.extra_offset()], "true_tau_x");
  EXPECT_EQ(h.back(), "extra2");
  // No duplicate names (the reader maps names to columns).
  auto sorted = h;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
  Layout bad;
  bad.markers = 0;
  EXPECT_TRUE(bad.validate());
  bad = Layout{};
  bad.poly_points = 1;
  EXPECT_TRUE(bad.validate());
  EXPECT_THROW(RowAssembler{bad}, std::invalid_argument);
}

TEST(RowAssembler, OneRowPerMarkerFrameWithTheLatestOfEveryStream) {
  const Curve c = curve();
  Layout l;
  l.shape_points = 3;
  RowAssembler as(l);
  EXPECT_FALSE(as.on_wire_state({5'000'000'000LL, (Vec6() << 1, 2, 3, 4, 5, 6).finished(), 16u, 7u}));
  // The newer state replaces it.
  const Vec6 a = (Vec6() << 0.01, -0.02, 0.03, -0.4, 0.5, -0.6).finished();
  EXPECT_FALSE(as.on_wire_state({6'250'000'000LL, a, 16u, 8u}));
  as.on_raw_wrench({6'000'000'000LL, (Vec6() << 9, 8, 7, 6, 5, 4).finished()});
  ArmSample arm;
  arm.stamp_ns = 6'100'000'000LL;
  arm.b = Pose(Eigen::Translation3d(0.5, 0.1, -0.05) * Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  arm.base_world = Pose(Eigen::Translation3d(0, 0, 1));
  arm.second_world = arm.base_world * arm.b;
  arm.moving = true;
  as.on_arm(arm);
  ShapeSample sh;
  sh.stamp_ns = 6'200'000'000LL;
  sh.points = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.2, 0.01, 0)};
  sh.point_std = {0.0, 0.001, 0.002};
  sh.stable = true;
  sh.source_sequence = 8;
  as.on_shape(sh);

  // Shuffled, marker 4 occluded.
  MarkerSample m;
  m.stamp_ns = 6'300'000'000LL;
  std::vector<int> idx = {3, 9, 0, 10, 1, 7, 2, 8, 5, 6};
  for (int i : idx) m.points.push_back(c.markers[static_cast<std::size_t>(i)]);
  const auto row = as.on_markers(m);
  ASSERT_TRUE(row);
  ASSERT_EQ(row->size(), l.columns());
  const auto& r = *row;
  EXPECT_EQ(r[Layout::kSample], 0.0);
  EXPECT_DOUBLE_EQ(r[Layout::kTime], 6.3);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(r[Layout::kWrench + static_cast<std::size_t>(i)], a(i));
  EXPECT_EQ(r[Layout::kStateFlags], 16.0);
  EXPECT_EQ(r[Layout::kStateFlags + 1], 8.0);
  EXPECT_DOUBLE_EQ(r[Layout::kStateFlags + 2], 6.25);
  EXPECT_EQ(r[Layout::kRaw], 9.0);
  EXPECT_EQ(r[Layout::kRaw + 5], 4.0);
  EXPECT_EQ(r[Layout::kMarkersVisible], 10.0);
  EXPECT_EQ(r[Layout::kMarkersOrder], 2.0);  // ordered by the marker pipeline
  // Order recovered: base first, the occluded one skipped, the last slot empty.
  const std::vector<int> expect = {0, 1, 2, 3, 5, 6, 7, 8, 9, 10};
  for (std::size_t k = 0; k < expect.size(); ++k)
    for (int d = 0; d < 3; ++d)
      EXPECT_EQ(r[Layout::kMarkers + 3 * k + static_cast<std::size_t>(d)],
                c.markers[static_cast<std::size_t>(expect[k])](d))
          << "slot " << k;
  EXPECT_TRUE(std::isnan(r[Layout::kMarkers + 30]));
  // The polynomial lies on the wire (degree 6 through 10 markers and the base: a few mm at most).
  double worst = 0;
  for (int k = 0; k < l.poly_points; ++k) {
    const std::size_t o = l.poly_offset() + 3 * static_cast<std::size_t>(k);
    const Vec3 p(r[o], r[o + 1], r[o + 2]);
    ASSERT_TRUE(p.allFinite()) << k;
    worst = std::max(worst, estimation::distance_to_polyline(c.truth, p));
  }
  EXPECT_LT(worst, 0.004);
  EXPECT_NEAR(r[l.poly_offset()], 0.0, 1e-3);  // starts at the base point
  // Arm: b as position + unit quaternion (w, x, y, z) of a 0.3 rad turn about z.
  const std::size_t ao = l.arm_offset();
  EXPECT_DOUBLE_EQ(r[ao], 0.5);
  EXPECT_DOUBLE_EQ(r[ao + 2], -0.05);
  EXPECT_NEAR(r[ao + 3], std::cos(0.15), 1e-12);
  EXPECT_NEAR(r[ao + 6], std::sin(0.15), 1e-12);
  EXPECT_DOUBLE_EQ(r[ao + 7 + 2], 1.0);  // base z in the world
  EXPECT_EQ(r[ao + 21], 1.0);
  EXPECT_DOUBLE_EQ(r[ao + 22], 6.1);
  const std::size_t so = l.shape_offset();
  EXPECT_EQ(r[so], 1.0);
  EXPECT_EQ(r[so + 1], 8.0);
  EXPECT_DOUBLE_EQ(r[so + 3 + 6 + 1], 0.01);  // s2_y
  EXPECT_EQ(r[so + 3 + 9 + 2], 0.002);        // s2_std
  EXPECT_EQ(as.counts().rows, 1u);
  EXPECT_EQ(as.counts().marker_frames, 1u);
  EXPECT_EQ(as.counts().wire_states, 2u);

  // Source-ordered markers are kept in their order (code 1); the next row counts on.
  MarkerSample ordered;
  ordered.ordered = true;
  ordered.points = {c.markers[0], c.markers[5]};
  const auto r2 = as.on_markers(ordered);
  ASSERT_TRUE(r2);
  EXPECT_EQ((*r2)[Layout::kSample], 1.0);
  EXPECT_EQ((*r2)[Layout::kMarkersOrder], 1.0);
  EXPECT_EQ((*r2)[Layout::kMarkers + 3], c.markers[5].x());
  EXPECT_TRUE(std::isnan((*r2)[l.poly_offset()]));  // 2 markers + base < degree 6 + 1
}

TEST(RowAssembler, AFrameThatCannotBeOrderedIsKeptAsReceived) {
  RowAssembler as(Layout{});
  MarkerSample m;  // nothing near the base point: cannot be ordered
  m.points = {Vec3(0.5, 0, 0), Vec3(0.6, 0.1, 0), Vec3(0.4, -0.1, 0)};
  const auto r = as.on_markers(m);
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)[Layout::kMarkersOrder], 0.0);
  EXPECT_EQ((*r)[Layout::kMarkers], 0.5);
  EXPECT_EQ((*r)[Layout::kMarkers + 3], 0.6);
  EXPECT_TRUE(std::isnan((*r)[Layout{}.poly_offset()]));
  EXPECT_TRUE(std::isnan((*r)[Layout::kWrench]));  // no wire state yet
  EXPECT_EQ(as.counts().markers_unordered, 1u);
  // Too many markers: the first `markers` kept, counted.
  MarkerSample many;
  many.ordered = true;
  for (int k = 0; k < 13; ++k) many.points.emplace_back(0.05 * k, 0, 0);
  const auto r2 = as.on_markers(many);
  ASSERT_TRUE(r2);
  EXPECT_EQ((*r2)[Layout::kMarkersVisible], 13.0);
  EXPECT_EQ((*r2)[Layout::kMarkers + 30], 0.5);
  EXPECT_EQ(as.counts().markers_truncated, 1u);
}

TEST(RowAssembler, WireStateTriggerGivesOneRowPerState) {
  RowAssembler as(Layout{}, Trigger::kWireState);
  MarkerSample m;
  m.ordered = true;
  m.points = {Vec3(0.01, 0, 0)};
  EXPECT_FALSE(as.on_markers(m));
  for (int i = 0; i < 3; ++i) {
    const auto r = as.on_wire_state({i * 1'000'000LL, Vec6::Constant(i), 0u, static_cast<std::uint64_t>(i)});
    ASSERT_TRUE(r);
    EXPECT_EQ((*r)[Layout::kSample], i);
    EXPECT_EQ((*r)[Layout::kWrench + 3], i);
    EXPECT_EQ((*r)[Layout::kMarkers], 0.01);  // the latest marker frame
  }
}

/// The recorder's gate: no row before every required stream has a sample (at most max_wait
/// after the first trigger), none while the wire state is older than max_state_age; counted,
/// never numbered.
TEST(RowAssembler, TheGateKeepsRowsThatCannotBeFilledOut) {
  Layout l;
  l.shape_points = 0;
  RowAssembler as(l);
  RowGate g;
  g.required = kStreamWireState | kStreamArm;
  g.max_wait_ns = 1'000'000'000LL;
  g.max_state_age_ns = 500'000'000LL;
  as.set_gate(g);
  MarkerSample m;
  m.ordered = true;
  m.points = {Vec3(0.01, 0, 0)};
  auto frame = [&](std::int64_t ns) {
    m.stamp_ns = ns;
    return as.on_markers(m);
  };
  EXPECT_FALSE(frame(0));  // nothing yet
  (void)as.on_wire_state({5'000'000LL, Vec6::Constant(1), 16u, 1u});
  EXPECT_FALSE(frame(10'000'000LL));  // no arm state yet
  EXPECT_EQ(as.counts().skipped_waiting, 2u);
  as.on_arm(ArmSample{});
  auto r = frame(20'000'000LL);
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)[Layout::kSample], 0.0);  // the first row is row 0
  EXPECT_EQ((*r)[Layout::kWrench], 1.0);
  EXPECT_EQ(as.received(), kStreamWireState | kStreamArm | kStreamMarkers);
  // The wire state goes silent: rows stop once it is older than 0.5 s, and come back with it.
  EXPECT_TRUE(frame(505'000'000LL));
  EXPECT_FALSE(frame(506'000'000LL));
  EXPECT_EQ(as.counts().skipped_stale_state, 1u);
  (void)as.on_wire_state({600'000'000LL, Vec6::Constant(2), 16u, 2u});
  r = frame(610'000'000LL);
  ASSERT_TRUE(r);
  EXPECT_EQ((*r)[Layout::kSample], 2.0);
  // A required stream that never comes: rows after max_wait, its columns NaN.
  RowAssembler late(l);
  g.required = kStreamWireState | kStreamShape;
  late.set_gate(g);
  (void)late.on_wire_state({0, Vec6::Constant(1), 16u, 1u});
  EXPECT_FALSE(late.on_markers(m));  // first trigger at 610 ms
  (void)late.on_wire_state({1'600'000'000LL, Vec6::Constant(3), 16u, 2u});
  m.stamp_ns = 1'611'000'000LL;
  r = late.on_markers(m);
  ASSERT_TRUE(r);
  EXPECT_TRUE(std::isnan((*r)[l.shape_offset()]));
  EXPECT_EQ(late.counts().skipped_waiting, 1u);
}

/// The file written by CsvWriter, read back by the project's reader: exact values (shortest
/// round-trip decimal), marker count, sample index; NaN markers read as missing.
TEST(CsvWriter, RowsReadBackExactlyByTheRecordingReader) {
  const std::string dir = fresh_dir("roundtrip");
  ASSERT_EQ(prepare_output_dir(dir), std::nullopt);
  const Curve c = curve();
  Layout l;
  l.shape_points = 0;
  RowAssembler as(l);
  CsvWriter w;
  ASSERT_EQ(w.open(dir + "/samples.csv", l.header()), std::nullopt);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<Vec6> wrenches;
  for (int i = 0; i < 20; ++i) {
    Vec6 a;
    for (int k = 0; k < 6; ++k) a(k) = N(rng) / 3.0;  // arbitrary binary fractions
    wrenches.push_back(a);
    (void)as.on_wire_state({i * 10'000'000LL, a, 16u, static_cast<std::uint64_t>(i)});
    MarkerSample m;
    m.stamp_ns = i * 10'000'000LL;
    m.points = c.markers;
    if (i % 4 == 1) m.points.pop_back();  // the tip marker occluded
    std::shuffle(m.points.begin(), m.points.end(), rng);
    const auto row = as.on_markers(m);
    ASSERT_TRUE(row);
    ASSERT_EQ(w.write(*row), std::nullopt);
  }
  EXPECT_EQ(w.rows(), 20u);
  EXPECT_TRUE(w.write(std::vector<double>(3, 0.0)));  // wrong size refused
  w.close();
  std::vector<sensing::CalibrationRecord> recs;
  ASSERT_EQ(sensing::read_calibration_csv(dir + "/samples.csv", recs), std::nullopt);
  ASSERT_EQ(recs.size(), 20u);
  for (std::size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(recs[i].index, static_cast<std::int64_t>(i));
    for (int k = 0; k < 6; ++k) EXPECT_EQ(recs[i].raw(k), wrenches[i](k)) << i;  // bit-exact
    ASSERT_EQ(recs[i].markers.size(), 11u);
    EXPECT_EQ(recs[i].markers[0], c.markers[0]);
    EXPECT_EQ(recs[i].markers[3], c.markers[3]);
    EXPECT_EQ(recs[i].markers[10].allFinite(), i % 4 != 1) << i;
    EXPECT_EQ(recs[i].state_flags, 16u) << i;  // the state_flags column
  }
  // Never overwritten: neither by the writer nor through the output directory check.
  CsvWriter again;
  EXPECT_TRUE(again.open(dir + "/samples.csv", l.header()));
  EXPECT_TRUE(prepare_output_dir(dir));
  std::filesystem::remove_all(dir);
}

/// A writer killed in the middle of its last row: the reader refuses the file, naming the torn
/// row, however the cut falls (inside a number, the row then still has every column; or between
/// cells); cut right after a line end, the complete rows read.
TEST(CsvWriter, ATornLastRowIsDetectedByTheReader) {
  const std::string dir = fresh_dir("torn");
  Layout l;
  l.markers = 2;
  l.poly_points = 0;
  l.shape_points = 0;
  RowAssembler as(l);
  CsvWriter w;
  ASSERT_EQ(w.open(dir + "/samples.csv", l.header()), std::nullopt);
  for (int i = 0; i < 3; ++i) {
    (void)as.on_wire_state({0, Vec6::Constant(0.123456789 + i), 0u, 1u});
    MarkerSample m;
    m.ordered = true;
    m.points = {Vec3(0.01, 0.02, 0.03), Vec3(0.1, 0.2, 0.3 + 1e-9 * i)};
    ASSERT_EQ(w.write(*as.on_markers(m)), std::nullopt);
  }
  w.close();
  std::ifstream in(dir + "/samples.csv", std::ios::binary);
  const std::string full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(full.back(), '\n');
  const std::size_t last_start = full.rfind('\n', full.size() - 2) + 1;
  const std::string path = dir + "/cut.csv";
  std::vector<sensing::CalibrationRecord> recs;
  // Cut 1, 2, 3 characters before the end (inside the last number: same column count) and in the
  // middle of the row.
  for (const std::size_t keep :
       {full.size() - 1, full.size() - 2, full.size() - 4, (last_start + full.size()) / 2}) {
    std::ofstream(path, std::ios::binary) << full.substr(0, keep);
    const auto e = sensing::read_calibration_csv(path, recs);
    ASSERT_TRUE(e) << "cut at " << keep;
    EXPECT_NE(e->find("line 4"), std::string::npos) << *e;
    EXPECT_NE(e->find("torn"), std::string::npos) << *e;
  }
  std::ofstream(path, std::ios::binary) << full.substr(0, last_start);
  ASSERT_EQ(sensing::read_calibration_csv(path, recs), std::nullopt);
  EXPECT_EQ(recs.size(), 2u);
  std::filesystem::remove_all(dir);
}

TEST(Meta, WrittenAtomicallyWithFramesUnitsVersionAndTheCallersFields) {
  const std::string dir = fresh_dir("meta");
  Layout l;
  l.extra = {"true_tau_x"};
  nlohmann::ordered_json f;
  f["source"] = {{"kind", "test"}};
  f["rows"] = 3;
  ASSERT_EQ(write_meta(dir, make_meta(l, f)), std::nullopt);
  f["rows"] = 5;
  ASSERT_EQ(write_meta(dir, make_meta(l, f)), std::nullopt);
  std::ifstream in(dir + "/meta.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["rows"], 5);
  EXPECT_EQ(j["source"]["kind"], "test");
  EXPECT_FALSE(j["ftwire_version"].get<std::string>().empty());
  EXPECT_EQ(j["layout"]["columns"].get<std::size_t>(), l.header().size());
  EXPECT_EQ(j["units"]["force"], "N");
  EXPECT_TRUE(j["frames"].contains("wrench"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/.meta.json.tmp"));
  EXPECT_TRUE(write_meta(dir + "/missing/deeper", make_meta(l, f)));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ftwire::dataset
