/// `ftwire estimate` and `ftwire calibrate-shape` on the real recording (issue #14).
///
/// Train on samples 0–754, report on 755–942 (the split):
/// 1. the last stdout line is exactly {"samples","failed","median_mm","mean_mm","p90_mm","max_mm",
///    "seconds"} in that order;
/// 2. --out rows recomputed here from the written centreline and the recording's markers (an
///    independent point-to-segment distance) give the same per-sample error and the same median;
/// 3. regression bounds on the out-of-sample median: the wrench-space linear calibration (21.6 mm
///    measured) below 25 mm, the shape-space quadratic one (13.4 mm measured) below 16.5 mm, and
///    a broken calibration (the raw wrench) far above;
/// 4. bad input: one line on stderr, exit 2; a sample with a NaN wrench is counted and named.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/cli_run.hpp"

namespace {
using namespace std::chrono_literals;
namespace t = ftwire::test;

const std::string kData = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
const std::vector<std::string> kWire{"--c", "0.042,0.055,0.055", "--length", "0.82"};

using t::CliRun;
using t::last_json;
using t::one_line;
using t::run_cli;
using t::with;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) cells.push_back(c);
  return cells;
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(f, l)) lines.push_back(l);
  return lines;
}

/// The first `rows` data rows of the recording (its training block when rows = 755).
std::string head(const std::string& dir, int rows) {
  const auto lines = read_lines(kData);
  const std::string path = dir + "/head.csv";
  std::ofstream f(path);
  for (int i = 0; i <= rows && i < static_cast<int>(lines.size()); ++i)
    f << lines[static_cast<std::size_t>(i)] << '\n';
  return path;
}

class EstimateE2e : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kData)) GTEST_SKIP() << "no shared data at " << kData;
    dir_ = t::temp_dir("e2e_estimate");
  }
  std::string dir_;
};

TEST_F(EstimateE2e, SummaryCsvAndRegressionBounds) {
  // Wrench-space linear calibration on the training block (ftwire calibrate, as in the issue).
  const std::string train = head(dir_, 755);
  const std::string lin = dir_ + "/lin.json";
  const CliRun cal =
      run_cli(with({"calibrate", "--from", train, "--ordered", "--fit", "linear", "--out", lin}, kWire));
  ASSERT_EQ(cal.rc, 0) << cal.err;

  const std::string csv = dir_ + "/est.csv";
  const CliRun e = run_cli(with({"estimate", "--from", kData, "--backend", "analytic", "--calibration", lin,
                                 "--range", "755:942", "--out", csv},
                                kWire));
  ASSERT_EQ(e.rc, 0) << e.err;
  const auto j = last_json(e.out);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"samples", "failed", "median_mm", "mean_mm", "p90_mm", "max_mm",
                                            "seconds"}));
  EXPECT_EQ(j["samples"], 188);
  EXPECT_EQ(j["failed"], 0);
  const double median = j["median_mm"].get<double>();
  EXPECT_LT(median, 25.0) << "wrench-space linear calibration, out of sample (21.6 mm when written)";
  EXPECT_GT(median, 5.0);
  EXPECT_LE(j["median_mm"].get<double>(), j["p90_mm"].get<double>());
  EXPECT_LE(j["p90_mm"].get<double>(), j["max_mm"].get<double>());

  // --out: recompute the error of every row from its centreline and the recording's markers.
  const auto rows = read_lines(csv);
  ASSERT_EQ(rows.size(), 189u);
  const auto header = split(rows[0]);
  ASSERT_EQ(header.size(), 9u + 3u * 200u);
  EXPECT_EQ(header[2], "error_mm");
  EXPECT_EQ(header.back(), "e199_z");
  const auto data = read_lines(kData);
  const auto dh = split(data[0]);
  const auto m0 = static_cast<std::size_t>(std::find(dh.begin(), dh.end(), "m0_x") - dh.begin());
  std::vector<double> errors;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto c = split(rows[r]);
    const int sample = std::stoi(c[0]);
    const auto d = split(data[static_cast<std::size_t>(sample) + 1]);
    ASSERT_EQ(std::stoi(d[0]), sample);
    std::vector<Eigen::Vector3d> pts;
    for (int k = 0; k < 200; ++k)
      pts.emplace_back(std::stod(c[9 + 3 * k]), std::stod(c[10 + 3 * k]), std::stod(c[11 + 3 * k]));
    double sum2 = 0.0;
    for (int k = 0; k < 11; ++k) {
      const Eigen::Vector3d x(std::stod(d[m0 + 3 * k]), std::stod(d[m0 + 3 * k + 1]),
                              std::stod(d[m0 + 3 * k + 2]));
      double best = 1e300;
      for (int i = 0; i + 1 < 200; ++i) {
        const Eigen::Vector3d ab = pts[i + 1] - pts[i];
        const double s = std::clamp(ab.dot(x - pts[i]) / ab.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (pts[i] + s * ab - x).squaredNorm());
      }
      sum2 += best;
    }
    const double mine = 1e3 * std::sqrt(sum2 / 11.0);
    EXPECT_NEAR(mine, std::stod(c[2]), 1e-4 * mine + 1e-6) << "sample " << sample;
    errors.push_back(mine);
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_NEAR(0.5 * (errors[93] + errors[94]), median, 1e-3);

  // A broken calibration (none: the raw wrench) is far off.
  const CliRun raw =
      run_cli(with({"estimate", "--from", kData, "--backend", "analytic", "--range", "755:942"}, kWire));
  ASSERT_EQ(raw.rc, 0) << raw.err;
  EXPECT_GT(last_json(raw.out)["median_mm"].get<double>(), 50.0);
}

TEST_F(EstimateE2e, ShapeSpaceCalibrationBeatsWrenchSpace) {
  const std::string cal = dir_ + "/shape.json";
  const CliRun s = run_cli(with({"calibrate-shape", "--from", kData, "--range", "0:754", "--ordered", "--fit",
                                 "quadratic", "--start-form", "linear", "--prior", "0.1", "--out", cal},
                                kWire));
  ASSERT_EQ(s.rc, 0) << s.err;
  const auto fit = last_json(s.out);
  EXPECT_EQ(fit["used"], 755);
  EXPECT_LT(fit["median_mm"].get<double>(), fit["median_mm_start"].get<double>());
  const CliRun e = run_cli(
      with({"estimate", "--from", kData, "--backend", "analytic", "--calibration", cal, "--range", "755:942"},
           kWire));
  ASSERT_EQ(e.rc, 0) << e.err;
  const double median = last_json(e.out)["median_mm"].get<double>();
  EXPECT_LT(median, 16.5) << "shape-space quadratic calibration, out of sample";
  // The loaded backend with a zero weight is the gravity-free model.
  const CliRun l = run_cli(with({"estimate", "--from", kData, "--backend", "loaded", "--gravity", "0,0,-9.81",
                                 "--rho-a", "0", "--calibration", cal, "--range", "755:942"},
                                kWire));
  ASSERT_EQ(l.rc, 0) << l.err;
  EXPECT_NEAR(last_json(l.out)["median_mm"].get<double>(), median, 1e-3);
}

TEST_F(EstimateE2e, BadInputIsOneLineAndExitTwo) {
  const auto lines = read_lines(kData);
  auto write = [&](const std::string& name, const std::vector<std::string>& ls) {
    const std::string p = dir_ + "/" + name;
    std::ofstream f(p);
    for (const auto& l : ls) f << l << '\n';
    return p;
  };
  const std::string short_row =
      write("short.csv", {lines[0], lines[1], lines[2].substr(0, lines[2].size() / 2)});
  const std::string no_col = write("nocol.csv", {lines[0].substr(lines[0].find(',') + 1), lines[1]});
  std::string nan_row = lines[6];
  {
    auto c = split(nan_row);
    c[4] = "nan";  // f_x of sample 5
    nan_row.clear();
    for (std::size_t i = 0; i < c.size(); ++i) nan_row += (i ? "," : "") + c[i];
  }
  const std::string nan_csv =
      write("nan.csv", {lines[0], lines[1], lines[2], lines[3], lines[4], lines[5], nan_row});
  const std::vector<std::vector<std::string>> bad{
      with({"estimate", "--from", dir_ + "/missing.csv", "--backend", "analytic"}, kWire),
      with({"estimate", "--from", short_row, "--backend", "analytic"}, kWire),
      with({"estimate", "--from", no_col, "--backend", "analytic"}, kWire),
      with({"estimate", "--from", kData, "--backend", "analytic", "--range", "9:3"}, kWire),
      with({"estimate", "--from", kData, "--backend", "analytic", "--range", "5000:6000"}, kWire),
      with({"estimate", "--from", kData, "--backend", "loaded"}, kWire),
      with({"estimate", "--from", kData, "--backend", "sncae"}, kWire),
      with({"estimate", "--from", kData, "--backend", "learned", "--model", dir_ + "/none.pt"}, kWire),
      with({"estimate", "--from", kData, "--backend", "learned", "--model", kData}, kWire),
      with({"estimate", "--from", kData, "--backend", "analytic", "--calibration", kData}, kWire),
      with({"estimate", "--from", kData, "--backend", "analytic", "--points", "50"}, kWire),
      {"estimate", "--from", kData, "--backend", "analytic"},
      with({"calibrate-shape", "--from", kData, "--range", "0:x", "--out", dir_ + "/c.json"}, kWire),
      with({"calibrate-shape", "--from", short_row, "--out", dir_ + "/c.json"}, kWire),
  };
  for (const auto& args : bad) {
    const CliRun r = run_cli(args);
    std::string cmd;
    for (const auto& a : args) cmd += a + " ";
    EXPECT_EQ(r.rc, 2) << cmd << "\n" << r.err;
    EXPECT_TRUE(one_line(r.err)) << cmd << "\n" << r.err;
  }
  const CliRun learned =
      run_cli(with({"estimate", "--from", kData, "--backend", "learned", "--model", kData}, kWire));
  // A CSV given as the model file (and a wire the model would carry itself): refused in one line.
  EXPECT_EQ(learned.rc, 2) << learned.err;
  EXPECT_TRUE(one_line(learned.err)) << learned.err;

  // A NaN wrench: that sample fails, is named, the others are estimated.
  const CliRun n = run_cli(with({"estimate", "--from", nan_csv, "--backend", "analytic"}, kWire));
  EXPECT_EQ(n.rc, 0) << n.err;
  const auto j = last_json(n.out);
  EXPECT_EQ(j["samples"], 6);
  EXPECT_EQ(j["failed"], 1);
  EXPECT_NE(n.err.find("sample 5: recorded wrench is not finite"), std::string::npos) << n.err;
}

}  // namespace
