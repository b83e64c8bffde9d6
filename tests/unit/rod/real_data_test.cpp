// Real-data check (issue 3 §7): shape fit of the Nitinol 2 mm / 820 mm recording
// (shared/data/nitinol-2mm-820) with the nominal c and L = 0.82 m. Every 10th sample is fitted,
// alternately from a cold start (global stage) and warm from the previous fitted sample.
// Asserts a median RMS marker residual ≤ 3 mm and no sample above 10 mm (no far local minimum).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "ftwire/rod/shape_fit.hpp"

namespace ftwire::rod {
namespace {

TEST(RodRealData, Nitinol2mmShapeFitAtMarkers) {
  const std::string path = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << "data not found: " << path;
  std::string line;
  std::getline(in, line);
  WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  std::vector<double> cold;
  std::vector<double> warm;
  std::vector<double> seconds;
  Vec6 prev = Vec6::Zero();
  bool have_prev = false;
  int row = 0;
  while (std::getline(in, line)) {
    if (row++ % 10 != 0) continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_GE(v.size(), 40u);
    std::vector<Vec3> markers;
    for (int k = 0; k < 11; ++k) markers.emplace_back(v[7 + 3 * k], v[8 + 3 * k], v[9 + 3 * k]);
    FitOptions o;
    o.ordered = true;
    const bool use_warm = have_prev && (row / 10) % 2 == 1;
    if (use_warm) o.seed = prev;
    const FitResult r = fit_shape(p, markers, o);
    ASSERT_TRUE(r.ok) << r.error;
    (use_warm ? warm : cold).push_back(r.rms);
    seconds.push_back(r.seconds);
    EXPECT_LT(r.rms, 0.010) << "sample " << v[0] << " stuck in a far local minimum";
    prev = r.a;
    have_prev = true;
  }
  std::vector<double> all = cold;
  all.insert(all.end(), warm.begin(), warm.end());
  ASSERT_GT(all.size(), 50u);
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
  };
  std::sort(all.begin(), all.end());
  const double p90 = all[all.size() * 9 / 10];
  std::printf(
      "real data: %zu samples (%zu cold, %zu warm): RMS median %.2f mm (cold %.2f, warm %.2f), p90 %.2f mm, "
      "max %.2f mm; time median %.1f ms\n",
      all.size(), cold.size(), warm.size(), 1e3 * median(all), 1e3 * median(cold), 1e3 * median(warm),
      1e3 * p90, 1e3 * all.back(), 1e3 * median(seconds));
  EXPECT_LE(median(all), 0.003);
}

}  // namespace
}  // namespace ftwire::rod
