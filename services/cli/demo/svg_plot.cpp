#include "demo/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace ftwire::cli::demo {

std::vector<double> SvgPlot::ticks(double lo, double hi, int max_ticks) {
  std::vector<double> out;
  if (!(hi > lo) || max_ticks < 1) return out;
  const double raw = (hi - lo) / max_ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0) {
    const double v = k * step;
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return out;
}

std::string SvgPlot::svg() const {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series_)
    for (const auto& [x, y] : s.xy) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    }
  if (x0 > x1) {
    x0 = 0;
    x1 = 1;
    y0 = 0;
    y1 = 1;
  }
  const double W = kWidth, H = kHeight, ml = 60, mr = 140, mt = 30, mb = 40;
  const double pw = W - ml - mr, ph = H - mt - mb;
  if (x1 - x0 < 1e-12) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  if (y1 - y0 < 1e-12) {
    y0 -= 0.5;
    y1 += 0.5;
  }
  // 5 % margin so the data does not touch the frame.
  const double mx = 0.05 * (x1 - x0), my = 0.05 * (y1 - y0);
  x0 -= mx;
  x1 += mx;
  y0 -= my;
  y1 += my;
  if (equal_) {
    // One scale for both axes; each axis then spans its side of the panel at that scale.
    const double s = std::min(pw / (x1 - x0), ph / (y1 - y0));
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * pw / s;
    x1 = cx + 0.5 * pw / s;
    y0 = cy - 0.5 * ph / s;
    y1 = cy + 0.5 * ph / s;
  }
  const double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
  auto px = [&](double x) { return ml + (x - x0) * sx; };
  auto py = [&](double y) { return mt + ph - (y - y0) * sy; };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>";
  o << "<rect x='" << ml << "' y='" << mt << "' width='" << pw << "' height='" << ph
    << "' fill='#fafafa' stroke='#999'/>";
  o << "<text x='" << ml << "' y='18' font-size='13' font-weight='bold'>" << title_ << "</text>";
  o << "<text x='" << ml + pw / 2 << "' y='" << H - 8 << "' text-anchor='middle'>" << xl_ << "</text>";
  o << "<text x='14' y='" << mt + ph / 2 << "' transform='rotate(-90 14 " << mt + ph / 2
    << ")' text-anchor='middle'>" << yl_ << "</text>";
  char buf[64];
  for (double xv : ticks(x0, x1, 5)) {
    std::snprintf(buf, sizeof buf, "%.3g", xv);
    o << "<line class='tick' x1='" << px(xv) << "' y1='" << mt + ph << "' x2='" << px(xv) << "' y2='"
      << mt + ph + 3 << "' stroke='#999'/>";
    o << "<text class='xtick' x='" << px(xv) << "' y='" << mt + ph + 14 << "' text-anchor='middle'>" << buf
      << "</text>";
  }
  for (double yv : ticks(y0, y1, 5)) {
    std::snprintf(buf, sizeof buf, "%.3g", yv);
    o << "<line class='tick' x1='" << ml - 3 << "' y1='" << py(yv) << "' x2='" << ml << "' y2='" << py(yv)
      << "' stroke='#999'/>";
    o << "<text class='ytick' x='" << ml - 4 << "' y='" << py(yv) + 4 << "' text-anchor='end'>" << buf
      << "</text>";
  }
  int k = 0;
  for (const auto& s : series_) {
    o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.5'"
      << (s.dashed ? " stroke-dasharray='5,3'" : "") << " points='";
    for (const auto& [x, y] : s.xy) {
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      o << px(x) << ',' << py(y) << ' ';
    }
    o << "'/>";
    o << "<line x1='" << W - mr + 8 << "' y1='" << mt + 8 + 14 * k << "' x2='" << W - mr + 28 << "' y2='"
      << mt + 8 + 14 * k << "' stroke='" << s.colour << "' stroke-width='2'"
      << (s.dashed ? " stroke-dasharray='5,3'" : "") << "/>";
    o << "<text x='" << W - mr + 32 << "' y='" << mt + 12 + 14 * k << "'>" << s.name << "</text>";
    ++k;
  }
  o << "</svg>";
  return o.str();
}

}  // namespace ftwire::cli::demo
