/// The demo report's shape plots: equal aspect (one metre is as long on both axes) and tick
/// labels that never collide — the x–z view of a nearly flat wire used to stack all five y labels
/// on one spot.
#include "demo/svg_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>

namespace ftwire::cli::demo {
namespace {

struct Tick {
  double pos;    ///< px along the axis
  double value;  ///< label value
};

/// Tick labels of class `cls` ('xtick' or 'ytick'): their x (xtick) or y (ytick) position.
std::vector<Tick> ticks(const std::string& svg, const std::string& cls) {
  std::vector<Tick> out;
  const std::regex re("<text class='" + cls + "' x='([-0-9.e]+)' y='([-0-9.e]+)'[^>]*>([^<]+)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back({std::stod((*it)[cls == "xtick" ? 1 : 2]), std::stod((*it)[3])});
  return out;
}

/// A wire 0.6 m long along x, sagging by 4 mm in z: the x–z projection of a near-flat goal.
SvgPlot flat_wire() {
  SvgPlot p("Goal 1 (x–z)", "x (m)", "z (m)");
  std::vector<std::pair<double, double>> xz;
  for (int k = 0; k <= 40; ++k) {
    const double x = 0.6 * k / 40.0;
    xz.emplace_back(x, -0.004 * std::sin(M_PI * x / 0.6));
  }
  p.add("truth", "#d62728", xz);
  p.equal_axes();
  return p;
}

TEST(SvgPlot, NiceTicks) {
  const auto u = SvgPlot::ticks(0.0, 1.0, 5);
  ASSERT_EQ(u.size(), 6u);
  for (std::size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(u[i], 0.2 * static_cast<double>(i), 1e-12);
  const auto t = SvgPlot::ticks(-0.013, 0.031, 5);
  ASSERT_GE(t.size(), 3u);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], 0.01, 1e-12);
  EXPECT_GE(t.front(), -0.013);
  EXPECT_LE(t.back(), 0.031);
  EXPECT_TRUE(SvgPlot::ticks(1.0, 1.0).empty());
}

TEST(SvgPlot, EqualAspectFlatWireHasSpreadLabels) {
  const std::string svg = flat_wire().svg();
  const auto y = ticks(svg, "ytick");
  const auto x = ticks(svg, "xtick");
  ASSERT_GE(y.size(), 3u) << svg;
  ASSERT_GE(x.size(), 3u);
  // Labels 11 px high: at least 14 px apart; x labels (up to ~5 characters) at least 40 px.
  for (std::size_t i = 1; i < y.size(); ++i) EXPECT_GE(std::abs(y[i].pos - y[i - 1].pos), 14.0);
  for (std::size_t i = 1; i < x.size(); ++i) EXPECT_GE(std::abs(x[i].pos - x[i - 1].pos), 40.0);
  // Equal aspect: px per metre the same on both axes (y grows upwards on paper, down in SVG).
  const double kx = (x.back().pos - x.front().pos) / (x.back().value - x.front().value);
  const double ky = -(y.back().pos - y.front().pos) / (y.back().value - y.front().value);
  EXPECT_NEAR(kx / ky, 1.0, 1e-6);
  // Every label inside the SVG.
  for (const auto& t : y) EXPECT_TRUE(t.pos > 0 && t.pos < SvgPlot::kHeight);
  for (const auto& t : x) EXPECT_TRUE(t.pos > 0 && t.pos < SvgPlot::kWidth);
}

TEST(SvgPlot, LabelsAreDistinct) {
  // "%.3g" of near values used to print the same text several times.
  const auto y = ticks(flat_wire().svg(), "ytick");
  for (std::size_t i = 1; i < y.size(); ++i) EXPECT_NE(y[i].value, y[i - 1].value);
}

}  // namespace
}  // namespace ftwire::cli::demo
