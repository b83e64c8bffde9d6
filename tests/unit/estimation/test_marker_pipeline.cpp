/// Marker pipeline (estimation/marker_pipeline.hpp) on markers of a model wire (11 at equal arc
/// lengths of a sagging, bent 0.82 m Nitinol wire under its weight, as a mocap sees it): shuffled,
/// some occluded, 0.5 mm noise. Order recovered; degree-6 polynomial resampled at 100 equal-arc
/// points against the true centreline; frames with a large gap refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "ftwire/estimation/marker_pipeline.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/metric.hpp"

namespace ftwire::estimation {
namespace {

using geometry::Vec3;
using geometry::Vec6;

struct Wire {
  std::vector<Vec3> truth;    ///< 801 centreline points, m
  std::vector<Vec3> markers;  ///< 11 noise-free markers at t = k L / 10, m
};

Wire wire(const Vec6& a_hat) {
  rod::WireParams p;
  p.c = Vec3(0.042, 0.055, 0.055);
  p.L = 0.82;
  rod::ForwardOptions o;
  o.points = 801;
  o.frames = true;
  o.stability = false;
  o.self_intersection = false;
  o.jacobian = false;
  o.load = Vec3(-0.2, 0.0, 0.0);  // its weight, N/m
  const rod::ForwardResult r = rod::forward(p, rod::denormalise(p, a_hat), o);
  EXPECT_TRUE(r.ok) << r.error;
  Wire w;
  w.truth = r.points;
  for (int k = 0; k <= 10; ++k) w.markers.push_back(r.points[static_cast<std::size_t>(80 * k)]);
  return w;
}

const std::vector<Vec6> kShapes{(Vec6() << 0.1, 2.0, 0.5, -3.0, 1.0, 1.5).finished(),
                                (Vec6() << -0.3, 3.0, -1.0, -5.0, 2.5, -1.0).finished(),
                                (Vec6() << 0.2, 1.0, 2.0, -1.0, -2.0, 3.0).finished()};

TEST(MarkerPipeline, OrdersShuffledOccludedNoisyMarkers) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0.0, 0.5e-3);
  int frames = 0;
  for (const Vec6& s : kShapes) {
    const Wire w = wire(s);
    for (int trial = 0; trial < 20; ++trial) {
      // Occlude one or two markers (not the first: the base is always seen), shuffle, add noise.
      std::vector<int> ids;
      for (int k = 0; k <= 10; ++k) ids.push_back(k);
      std::shuffle(ids.begin() + 1, ids.end(), rng);
      const int drop = 1 + trial % 2;
      std::vector<int> seen(ids.begin(), ids.end() - drop);
      std::shuffle(seen.begin(), seen.end(), rng);
      std::vector<Vec3> m;
      for (int id : seen) m.push_back(w.markers[static_cast<std::size_t>(id)] + Vec3(N(rng), N(rng), N(rng)));
      m.insert(m.begin() + 3, Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));  // a lost one
      seen.insert(seen.begin() + 3, -1);
      const MarkerOrder o = order_markers(m);
      ASSERT_TRUE(o.ok) << o.error;
      std::vector<int> got;
      for (int i : o.order) got.push_back(seen[static_cast<std::size_t>(i)]);
      std::vector<int> want;
      for (int id : seen)
        if (id >= 0) want.push_back(id);
      std::sort(want.begin(), want.end());
      EXPECT_EQ(got, want) << "shape " << frames / 20 << " trial " << trial;
      ++frames;
    }
  }
}

TEST(MarkerPipeline, PolynomialResampledAtEqualArcFollowsTheWire) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> N(0.0, 0.5e-3);
  for (const Vec6& s : kShapes) {
    const Wire w = wire(s);
    std::vector<Vec3> m;
    for (const auto& x : w.markers) m.push_back(x + Vec3(N(rng), N(rng), N(rng)));
    const MarkerPolynomial poly = fit_marker_polynomial(m, 6, /*anchor_base=*/false);
    ASSERT_TRUE(poly.ok) << poly.error;
    EXPECT_LT(poly.rms_m, 2e-3);
    const auto pts = resample_equal_arc(poly, 100);
    ASSERT_EQ(pts.size(), 100u);
    double worst = 0.0;
    for (const auto& p : pts) worst = std::max(worst, distance_to_polyline(w.truth, p));
    EXPECT_LT(worst, 4e-3) << "polynomial vs the true centreline";
    // Equal arc length: every chord the same within 1 %, total ≈ the marker span (0.82 m).
    double total = 0.0;
    for (std::size_t i = 1; i < pts.size(); ++i) total += (pts[i] - pts[i - 1]).norm();
    for (std::size_t i = 1; i < pts.size(); ++i)
      EXPECT_NEAR((pts[i] - pts[i - 1]).norm(), total / 99.0, 0.01 * total / 99.0) << i;
    EXPECT_NEAR(total, 0.82, 0.01);
    EXPECT_LT((pts.front() - w.markers.front()).norm(), 3e-3);
    EXPECT_LT((pts.back() - w.markers.back()).norm(), 3e-3);
  }
}

TEST(MarkerPipeline, RefusesFramesThatCannotBeOrdered) {
  const Wire w = wire(kShapes[0]);
  // Four consecutive markers occluded: a 0.41 m gap, longer than the 0.3 m spacing limit.
  std::vector<Vec3> gap(w.markers.begin(), w.markers.begin() + 4);
  gap.insert(gap.end(), w.markers.begin() + 8, w.markers.end());
  EXPECT_FALSE(order_markers(gap).ok);
  // The base marker occluded and the next ones too: nothing near the base.
  std::vector<Vec3> far(w.markers.begin() + 3, w.markers.end());
  const MarkerOrder o = order_markers(far);
  EXPECT_FALSE(o.ok);
  EXPECT_NE(o.error.find("base"), std::string::npos) << o.error;
  EXPECT_FALSE(order_markers({Vec3::Zero()}).ok);
  EXPECT_FALSE(fit_marker_polynomial({Vec3::Zero(), Vec3::UnitX()}, 6, false).ok);
  EXPECT_TRUE(resample_equal_arc(MarkerPolynomial{}, 100).empty());
}

}  // namespace
}  // namespace ftwire::estimation

namespace ftwire::estimation {
namespace {

using geometry::Vec3;

/// Real markers (shared/data, first 60 frames), shuffled → order → degree-6 fit → 100 points at
/// equal arc length: the order must be the recording's (m0..m10), and the curve follow the markers
/// (median RMS below 6 mm: a degree-6 polynomial cannot do better on this wire). The recording's own p0..p99
/// are a different degree-6 curve (NOT at equal arc length: chords of 7 to 11 mm, exactly through the end
/// markers; its parametrisation is not published): the two-sided distance to it is printed, not asserted (≈ 8
/// mm median).
TEST(MarkerPipeline, OrdersAndFitsRealMarkers) {
  const std::string path = FTWIRE_DATA_DIR "/nitinol-2mm-820/samples.csv";
  std::ifstream f(path);
  if (!f) GTEST_SKIP() << "no shared data at " << path;
  std::string line;
  std::getline(f, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) header.push_back(c);
  }
  const auto col = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::size_t m0 = col("m0_x");
  const std::size_t p0 = col("p0_x");
  ASSERT_LT(p0, header.size());
  std::mt19937_64 rng(3);
  std::vector<double> worst_all;
  std::vector<double> fit_rms;
  for (int row = 0; row < 60 && std::getline(f, line); ++row) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
    std::vector<Vec3> markers;
    for (std::size_t k = 0; k < 11; ++k)
      markers.emplace_back(v[m0 + 3 * k], v[m0 + 3 * k + 1], v[m0 + 3 * k + 2]);
    std::vector<int> ids{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<Vec3> shuffled;
    for (int id : ids) shuffled.push_back(markers[static_cast<std::size_t>(id)]);
    const MarkerOrder o = order_markers(shuffled);
    ASSERT_TRUE(o.ok) << "row " << row << ": " << o.error;
    for (std::size_t k = 0; k < 11; ++k)
      EXPECT_EQ(ids[static_cast<std::size_t>(o.order[k])], static_cast<int>(k));
    markers = shuffled;
    std::vector<Vec3> ordered;
    for (int i : o.order) ordered.push_back(markers[static_cast<std::size_t>(i)]);
    const MarkerPolynomial poly = fit_marker_polynomial(ordered, 6, false);
    ASSERT_TRUE(poly.ok) << poly.error;
    const auto pts = resample_equal_arc(poly, 100);
    const MarkerError me = marker_error(pts, ordered);
    ASSERT_TRUE(me.ok);
    fit_rms.push_back(me.rms_m);
    std::vector<Vec3> ref;
    for (std::size_t k = 0; k < 100; ++k)
      ref.emplace_back(v[p0 + 3 * k], v[p0 + 3 * k + 1], v[p0 + 3 * k + 2]);
    double worst = 0.0;
    for (const auto& x : pts) worst = std::max(worst, distance_to_polyline(ref, x));
    for (const auto& x : ref) worst = std::max(worst, distance_to_polyline(pts, x));
    worst_all.push_back(worst);
  }
  std::sort(worst_all.begin(), worst_all.end());
  std::sort(fit_rms.begin(), fit_rms.end());
  std::cout << "marker RMS to our curve: median " << 1e3 * fit_rms[fit_rms.size() / 2] << " mm, max "
            << 1e3 * fit_rms.back() << " mm\n";
  // A degree-6 polynomial cannot follow the real wire to the model's 1.7 mm (3.2 mm median, 5.9 mm max when
  // written); a wrong order or parametrisation gives centimetres.
  EXPECT_LT(fit_rms[fit_rms.size() / 2], 6e-3);
  EXPECT_LT(fit_rms.back(), 12e-3);
  std::cout << "two-sided distance to the p0..p99 curve: median " << 1e3 * worst_all[worst_all.size() / 2]
            << " mm, max " << 1e3 * worst_all.back() << " mm\n";
}

}  // namespace
}  // namespace ftwire::estimation
