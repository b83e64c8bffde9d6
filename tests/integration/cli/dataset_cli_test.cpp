// `ftwire dataset` through the built executable: --filter (the sensing pipeline's low-pass before
// the rows) changes only the wrench columns — same walk, truth and markers for a seed — and cuts
// the force noise by the filter's noise bandwidth; meta.json records it; bad filter options exit 2
// with one line and write nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ftwire/test/child_process.hpp"
#include "ftwire/test/cli_run.hpp"
#include "ftwire/test/csv_table.hpp"

namespace {

using ftwire::test::one_line;
using ftwire::test::run_cli;

/// RMS over the three force axes of the standard deviation of measured − true force, N (per
/// axis: the uncalibrated sensor's cross-talk gives each axis its own offset).
double force_error_sd(const ftwire::test::CsvTable& c) {
  double var = 0;
  for (const std::string ax : {"f_x", "f_y", "f_z"}) {
    const auto m = c.column(ax);
    const auto t = c.column("true_" + ax);
    double s = 0, s2 = 0;
    const std::size_t n = std::min(m.size(), t.size());
    for (std::size_t i = 0; i < n; ++i) {
      const double e = m[i] - t[i];
      s += e;
      s2 += e * e;
    }
    const double mean = s / static_cast<double>(n);
    var += s2 / static_cast<double>(n) - mean * mean;
  }
  return std::sqrt(var / 3.0);
}

/// Equal element by element, an empty (occluded) cell equal to an empty one.
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

std::vector<std::string> base_args(const std::filesystem::path& out) {
  // The soft pre-curved cable (its forces are ~10x below the sensor's 0.05 N noise): 200 rows
  // 0.2 s apart (40 simulated s).
  return {"dataset", "--sim", "cable-3mm-500", "--samples", "200", "--stride", "20",
          "--seed",  "3",     "--out",         out.string()};
}

TEST(DatasetCli, LowPassFilterKeepsTheWalkAndCutsTheForceNoiseByItsBandwidth) {
  const std::filesystem::path dir = ftwire::test::temp_dir("dataset-cli");
  const auto raw = run_cli(base_args(dir / "raw"));
  ASSERT_EQ(raw.rc, 0) << raw.err;
  const auto lp =
      run_cli(ftwire::test::with(base_args(dir / "lp"), {"--filter", "butterworth2", "--cutoff-hz", "1"}));
  ASSERT_EQ(lp.rc, 0) << lp.err;
  EXPECT_EQ(ftwire::test::last_json(lp.out).at("rows"), 200);

  const auto a = ftwire::test::read_csv_table((dir / "raw" / "samples.csv").string());
  const auto b = ftwire::test::read_csv_table((dir / "lp" / "samples.csv").string());
  ASSERT_EQ(a.rows.size(), 200U);
  ASSERT_EQ(b.rows.size(), 200U);
  // The filter sits after the world: truth, arm and markers are the same rows bit for bit.
  for (const char* col :
       {"true_f_x", "true_tau_y", "true_b_x", "true_b_qw", "b_x", "b_qz", "m0_x", "m10_z"}) {
    ASSERT_EQ(a.col.count(col), 1U) << col;
    EXPECT_TRUE(same(a.column(col), b.column(col))) << col;
  }
  EXPECT_NE(a.column("f_x"), b.column("f_x"));

  // Unfiltered: one 100 Hz sample per row, error ≈ the sensor's 0.05 N noise.
  const double sd_raw = force_error_sd(a);
  EXPECT_GT(sd_raw, 0.035);
  EXPECT_LT(sd_raw, 0.07);
  // Butterworth, 2nd order, fc = 1 Hz at fs = 100 Hz: noise bandwidth (π / (2√2))·fc ≈ 1.11 Hz of
  // the 50 Hz Nyquist band, so the noise's sd falls to √(1.11 / 50) ≈ 0.15 of the raw one; the
  // filter's lag behind the moving arm adds a little.
  const double ratio = force_error_sd(b) / sd_raw;
  EXPECT_GT(ratio, 0.10);
  EXPECT_LT(ratio, 0.32);

  std::ifstream mf(dir / "lp" / "meta.json");
  const auto meta = nlohmann::json::parse(mf);
  const auto& filt = meta.at("sensor").at("filter");
  EXPECT_EQ(filt.at("type"), "butterworth2");
  EXPECT_DOUBLE_EQ(filt.at("cutoff_hz").get<double>(), 1.0);
  std::ifstream rf(dir / "raw" / "meta.json");
  EXPECT_TRUE(nlohmann::json::parse(rf).at("sensor").at("filter").at("cutoff_hz").is_null());
}

TEST(DatasetCli, BadFilterOptionsExit2WithOneLineAndWriteNothing) {
  const std::filesystem::path dir = ftwire::test::temp_dir("dataset-cli-bad");
  const std::vector<std::vector<std::string>> bad = {
      {"--filter", "median", "--cutoff-hz", "1"},        // unknown type
      {"--cutoff-hz", "1"},                              // a cutoff without a filter
      {"--filter", "butterworth2"},                      // a filter without a cutoff
      {"--filter", "first_order", "--cutoff-hz", "60"},  // above 0.49 × 100 Hz
      {"--filter", "butterworth2", "--cutoff-hz", "nan"},
      {"--filter", "butterworth2", "--cutoff-hz", "-1"},
  };
  int k = 0;
  for (const auto& extra : bad) {
    std::filesystem::path out = dir / "d";
    out += std::to_string(k++);
    const auto r = run_cli(ftwire::test::with(base_args(out), extra));
    EXPECT_EQ(r.rc, 2) << extra[0] << " " << extra[1];
    EXPECT_TRUE(one_line(r.err)) << r.err;
    EXPECT_NE(r.err.find("ftwire dataset:"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << out;
  }
}

}  // namespace
