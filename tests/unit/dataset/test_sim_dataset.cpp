/// Simulated datasets (sim/dataset_walk.hpp, `ftwire dataset --sim`): the written set reads back
/// with the project's reader, every marker lies on the true shape (the loaded rod model at the
/// row's true wrench, recomputed here) within the mocap noise, the rows are deterministic for a
/// seed, and bad options are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "ftwire/dataset/csv_writer.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/load.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/sim/dataset_walk.hpp"

namespace ftwire::sim {
namespace {

struct Written {
  SimDatasetResult result;
  std::string path;
  Vec3 gravity_base = Vec3::Zero();
  WorldConfig config;
};

std::string fresh_dir(const std::string& tag) {
  const auto d =
      std::filesystem::temp_directory_path() / ("ftwire-simds-" + tag + "-" + std::to_string(::getpid()) +
                                                "-" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(d);
  return d.string();
}

Written write_dataset(const std::string& preset, int samples, std::uint64_t seed, int stride,
                      const std::string& tag) {
  Written w;
  w.config = WorldConfig::from_preset(preset);
  w.config.seed = seed;
  w.config.sensor.drift_std.setZero();
  World world(w.config);
  w.gravity_base = world.gravity_base();
  sensing::Pipeline pipeline(pipeline_config_for(w.config.sensor, w.config.gravity));
  dataset::Layout layout;
  layout.shape_points = 0;
  layout.extra = sim_truth_columns();
  SimDatasetOptions o;
  o.samples = samples;
  o.seed = seed;
  o.stride = stride;
  const std::string dir = fresh_dir(tag);
  w.path = dir + "/samples.csv";
  dataset::CsvWriter csv;
  EXPECT_EQ(csv.open(w.path, layout.header()), std::nullopt);
  int calls = 0;
  w.result = walk_sim_dataset(
      world, pipeline, w.config.wire.params(), layout, o,
      [&](const std::vector<double>& r) { return csv.write(r); },
      [&](int rows) { EXPECT_EQ(rows, ++calls); });
  return w;
}

/// Rows of a CSV by column name.
struct Table {
  std::map<std::string, std::size_t> col;
  std::vector<std::vector<double>> rows;
  [[nodiscard]] double at(std::size_t r, const std::string& name) const { return rows[r][col.at(name)]; }
};
Table read_table(const std::string& path) {
  Table t;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  std::string cell;
  for (std::size_t i = 0; std::getline(hs, cell, ','); ++i) t.col[cell] = i;
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) r.push_back(std::strtod(cell.c_str(), nullptr));
    t.rows.push_back(std::move(r));
  }
  return t;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(SimDataset, ReadsBackAndEveryMarkerLiesOnTheTrueShapeWithinTheMocapNoise) {
  const Written w = write_dataset("nitinol-2mm-820", 120, 3, 2, "truth");
  ASSERT_TRUE(w.result.ok) << w.result.error;
  EXPECT_EQ(w.result.rows, 120);
  EXPECT_GE(w.result.waypoints, 1);
  // The project's reader (ftwire estimate / calibrate --from) takes it as is.
  std::vector<sensing::CalibrationRecord> recs;
  ASSERT_EQ(sensing::read_calibration_csv(w.path, recs), std::nullopt);
  ASSERT_EQ(recs.size(), 120u);
  const Table t = read_table(w.path);
  ASSERT_EQ(t.rows.size(), 120u);

  const rod::WireParams p = w.config.wire.params();
  rod::ForwardOptions fo;
  fo.points = 801;
  fo.jacobian = false;
  fo.stability = false;
  fo.self_intersection = false;
  fo.load = rod::weight(w.config.wire.rho_a, w.gravity_base);
  const double sigma = w.config.mocap.noise_std;
  double sum2 = 0.0;
  int n = 0, visible = 0;
  double worst = 0.0, t_prev = -1.0, moved = 0.0;
  for (std::size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(recs[i].index, static_cast<std::int64_t>(i));
    ASSERT_TRUE(recs[i].raw.allFinite()) << i;
    const double ts = t.at(i, "t_s");
    EXPECT_NEAR(ts - t_prev, i == 0 ? ts - t_prev : 2.0 / w.config.mocap.rate_hz, 1e-9) << i;  // stride 2
    t_prev = ts;
    Vec6 a;
    const char* names[6] = {"true_tau_x", "true_tau_y", "true_tau_z", "true_f_x", "true_f_y", "true_f_z"};
    for (int k = 0; k < 6; ++k) a(k) = t.at(i, names[k]);
    const rod::ForwardResult r = rod::forward(p, a, fo);
    ASSERT_TRUE(r.ok) << r.error;
    // The true tip is the arm's b (no contact, quasi-static).
    const Vec3 b(t.at(i, "b_x"), t.at(i, "b_y"), t.at(i, "b_z"));
    EXPECT_LT((r.tip.translation() - b).norm(), 1e-4) << "row " << i;
    if (i > 0) moved += (b - Vec3(t.at(i - 1, "b_x"), t.at(i - 1, "b_y"), t.at(i - 1, "b_z"))).norm();
    EXPECT_EQ(t.at(i, "markers_order"), 2.0) << "row " << i;  // every frame ordered
    for (const auto& m : recs[i].markers) {
      if (!m.allFinite()) continue;
      ++visible;
      const double d = estimation::distance_to_polyline(r.points, m);
      worst = std::max(worst, d);
      sum2 += d * d;
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  const double rms = std::sqrt(sum2 / n);
  // Isotropic noise σ per axis: the distance to the curve has the two normal components, RMS √2·σ.
  std::printf(
      "[ measured ] marker-to-true-shape RMS %.3f mm (√2σ = %.3f mm), worst %.3f mm, %d/%zu visible, "
      "arm moved %.0f mm\n",
      1e3 * rms, 1e3 * std::sqrt(2.0) * sigma, 1e3 * worst, visible, 11 * recs.size(), 1e3 * moved);
  EXPECT_GT(rms, 0.7 * std::sqrt(2.0) * sigma);
  EXPECT_LT(rms, 1.3 * std::sqrt(2.0) * sigma);
  EXPECT_LT(worst, 6.0 * sigma);
  // Occlusions at the mocap's 2 %: most markers visible, not all.
  EXPECT_GT(visible, static_cast<int>(0.9 * 11 * recs.size()));
  EXPECT_GT(moved, 0.01);  // the walk moves the arm
}

TEST(SimDataset, DeterministicForASeed) {
  const Written a = write_dataset("nitinol-3mm-820", 15, 5, 1, "det-a");
  const Written b = write_dataset("nitinol-3mm-820", 15, 5, 1, "det-b");
  const Written c = write_dataset("nitinol-3mm-820", 15, 6, 1, "det-c");
  ASSERT_TRUE(a.result.ok && b.result.ok && c.result.ok)
      << a.result.error << b.result.error << c.result.error;
  const std::string sa = slurp(a.path), sb = slurp(b.path), sc = slurp(c.path);
  EXPECT_FALSE(sa.empty());
  EXPECT_EQ(sa, sb);
  EXPECT_NE(sa, sc);
}

TEST(SimDataset, BadOptionsAreRefused) {
  WorldConfig wc = WorldConfig::from_preset("nitinol-3mm-820");
  World world(wc);
  sensing::Pipeline pipeline(pipeline_config_for(wc.sensor, wc.gravity));
  dataset::Layout layout;
  layout.extra = sim_truth_columns();
  int rows = 0;
  const DatasetRowSink sink = [&](const std::vector<double>&) -> std::optional<std::string> {
    ++rows;
    return std::nullopt;
  };
  SimDatasetOptions o;
  o.samples = 0;
  auto r = walk_sim_dataset(world, pipeline, wc.wire.params(), layout, o, sink);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("samples"), std::string::npos) << r.error;
  o.samples = 5;
  o.stride = 0;
  r = walk_sim_dataset(world, pipeline, wc.wire.params(), layout, o, sink);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("stride"), std::string::npos) << r.error;
  o.stride = 1;
  dataset::Layout no_truth;
  r = walk_sim_dataset(world, pipeline, wc.wire.params(), no_truth, o, sink);
  EXPECT_FALSE(r.ok);
  rod::WireParams bad = wc.wire.params();
  bad.L = -1;
  r = walk_sim_dataset(world, pipeline, bad, layout, o, sink);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(rows, 0);
  // A sink error stops the walk with that error; the rows before it were handed over.
  int taken = 0;
  r = walk_sim_dataset(world, pipeline, wc.wire.params(), layout, o,
                       [&](const std::vector<double>&) -> std::optional<std::string> {
                         if (++taken == 3) return std::string("disk full");
                         return std::nullopt;
                       });
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "disk full");
  EXPECT_EQ(r.rows, 2);
}

}  // namespace
}  // namespace ftwire::sim
