#pragma once
/// @file A minimal SVG line plot for the demo report: several series over shared axes,
/// auto-scaled, with "nice" ticks (1, 2 or 5 × 10^k) that never overlap. With equal_axes() one
/// metre is the same length on both axes and the axis with the smaller data span is widened to
/// fill the panel (centred on its data), so its ticks spread over the whole side instead of
/// crowding where the data is (a nearly flat wire seen from the side).
#include <string>
#include <utility>
#include <vector>

namespace ftwire::cli::demo {

class SvgPlot {
 public:
  SvgPlot(std::string title, std::string xlabel, std::string ylabel)
      : title_(std::move(title)), xl_(std::move(xlabel)), yl_(std::move(ylabel)) {}
  void add(std::string name, std::string colour, std::vector<std::pair<double, double>> xy,
           bool dashed = false) {
    series_.push_back({std::move(name), std::move(colour), std::move(xy), dashed});
  }
  void equal_axes() { equal_ = true; }
  [[nodiscard]] std::string svg() const;

  static constexpr double kWidth = 560, kHeight = 300;  ///< SVG size (px)
  /// Tick values over [lo, hi]: multiples of a 1/2/5·10^k step, at most `max_ticks` + 1 of them.
  static std::vector<double> ticks(double lo, double hi, int max_ticks = 5);

 private:
  struct Series {
    std::string name, colour;
    std::vector<std::pair<double, double>> xy;
    bool dashed;
  };
  std::string title_, xl_, yl_;
  std::vector<Series> series_;
  bool equal_ = false;
};

}  // namespace ftwire::cli::demo
