#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ftwire::cli::demo {
namespace {

nlohmann::json points_json(const std::vector<Point3>& ps) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : ps) j.push_back({p.x, p.y, p.z});
  return j;
}

/// A minimal SVG line plot: several series over a shared x axis, auto-scaled.
class Plot {
 public:
  Plot(std::string title, std::string xlabel, std::string ylabel)
      : title_(std::move(title)), xl_(std::move(xlabel)), yl_(std::move(ylabel)) {}
  void add(std::string name, std::string colour, std::vector<std::pair<double, double>> xy,
           bool dashed = false) {
    series_.push_back({std::move(name), std::move(colour), std::move(xy), dashed});
  }
  void equal_axes() { equal_ = true; }
  std::string svg() const {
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
    if (x1 - x0 < 1e-12) x1 = x0 + 1;
    if (y1 - y0 < 1e-12) y1 = y0 + 1;
    const double W = 560, H = 300, ml = 60, mr = 140, mt = 30, mb = 40;
    const double pw = W - ml - mr, ph = H - mt - mb;
    double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
    if (equal_) {
      sx = sy = std::min(sx, sy);
    }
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
    for (int i = 0; i <= 4; ++i) {
      const double xv = x0 + (x1 - x0) * i / 4, yv = y0 + (y1 - y0) * i / 4;
      std::snprintf(buf, sizeof buf, "%.3g", xv);
      o << "<text x='" << ml + (xv - x0) * sx << "' y='" << mt + ph + 14 << "' text-anchor='middle'>" << buf
        << "</text>";
      std::snprintf(buf, sizeof buf, "%.3g", yv);
      o << "<text x='" << ml - 4 << "' y='" << mt + ph - (yv - y0) * sy + 4 << "' text-anchor='end'>" << buf
        << "</text>";
    }
    int k = 0;
    for (const auto& s : series_) {
      o << "<polyline fill='none' stroke='" << s.colour << "' stroke-width='1.5'"
        << (s.dashed ? " stroke-dasharray='5,3'" : "") << " points='";
      for (const auto& [x, y] : s.xy) {
        if (!std::isfinite(x) || !std::isfinite(y)) continue;
        o << ml + (x - x0) * sx << ',' << mt + ph - (y - y0) * sy << ' ';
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

const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

}  // namespace

nlohmann::json to_json(const Record& r) {
  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : r.goals) {
    goals.push_back({{"shape_error_mm", g.shape_error_mm},
                     {"estimate_error_mm", g.estimate_error_mm},
                     {"steps", g.steps},
                     {"reached", g.reached},
                     {"final_error", g.final_error},
                     {"reason", g.reason},
                     {"seconds", g.seconds},
                     {"a_goal", g.a_goal},
                     {"goal_shape", points_json(g.goal_shape)},
                     {"true_shape", points_json(g.true_shape)}});
  }
  nlohmann::json j = {{"passed", r.passed},
                      {"failure", r.failure},
                      {"preset", r.preset},
                      {"seed", r.seed},
                      {"domain", r.domain},
                      {"quick", r.quick},
                      {"dds_security", r.secure},
                      {"identified",
                       {{"c", r.c_identified},
                        {"L", r.L_identified},
                        {"sigma_c", r.sigma_c},
                        {"sigma_L", r.sigma_L},
                        {"converged", r.converged},
                        {"seconds", r.identify_seconds}}},
                      {"truth", {{"c", r.c_true}, {"L", r.L_true}}},
                      {"goals", goals},
                      {"thresholds",
                       {{"shape_error_mm", r.shape_threshold_mm},
                        {"estimate_error_mm", r.estimate_threshold_mm},
                        {"parameter_relative", r.param_threshold}}},
                      {"seconds", r.seconds}};
  return j;
}

bool write_outputs(const Record& r, const std::string& dir, std::string* error) {
  {
    std::ofstream out(dir + "/summary.json");
    out << to_json(r).dump(2) << "\n";
    if (!out) {
      *error = "cannot write " + dir + "/summary.json";
      return false;
    }
  }
  Plot wrench("Wire state a (base wire frame)", "time (s)", "N·m / N");
  const char* names[] = {"τ1 (N·m)", "τ2 (N·m)", "τ3 (N·m)", "f1 (N)", "f2 (N)", "f3 (N)"};
  for (int i = 0; i < 6; ++i) {
    std::vector<std::pair<double, double>> xy;
    for (const auto& s : r.wrench) xy.emplace_back(s.t, s.a[static_cast<std::size_t>(i)]);
    wrench.add(names[i], kColours[i], std::move(xy));
  }
  Plot err("Control error ‖a_goal − ã‖ (normalised)", "time (s)", "error");
  for (std::size_t g = 0; g < r.goals.size(); ++g) {
    std::vector<std::pair<double, double>> xy;
    for (const auto& e : r.errors)
      if (e.goal == static_cast<int>(g)) xy.emplace_back(e.t, e.error);
    err.add("goal " + std::to_string(g + 1), kColours[g % 6], std::move(xy));
  }
  std::ostringstream html;
  html
      << "<!doctype html><html><head><meta charset='utf-8'><title>ftwire demo report</title>"
         "<style>body{font-family:sans-serif;max-width:1200px;margin:2em auto}table{border-collapse:collapse}"
         "td,th{border:1px solid #ccc;padding:4px 8px;text-align:right}</style></head><body>";
  html << "<h1>ftwire demo: " << (r.passed ? "PASSED" : "FAILED") << "</h1>";
  if (!r.failure.empty()) html << "<p><b>Failure:</b> " << r.failure << "</p>";
  char buf[256];
  std::snprintf(buf, sizeof buf, "<p>preset %s, seed %llu, DDS domain %d, %.1f s in all.</p>",
                r.preset.c_str(), static_cast<unsigned long long>(r.seed), r.domain, r.seconds);
  html << buf;
  html
      << "<h2>Identified parameters</h2><table><tr><th></th><th>c1</th><th>c2</th><th>c3</th><th>L</th></tr>";
  std::snprintf(buf, sizeof buf,
                "<tr><th>truth</th><td>%.4f</td><td>%.4f</td><td>%.4f</td><td>%.4f</td></tr>", r.c_true[0],
                r.c_true[1], r.c_true[2], r.L_true);
  html << buf;
  std::snprintf(buf, sizeof buf,
                "<tr><th>identified</th><td>%.4f</td><td>%.4f</td><td>%.4f</td><td>%.4f</td></tr>",
                r.c_identified[0], r.c_identified[1], r.c_identified[2], r.L_identified);
  html << buf << "</table>";
  html << "<h2>Goals</h2><table><tr><th>goal</th><th>reached</th><th>steps</th><th>final error</th><th>shape "
          "error (mm)</th><th>estimate error (mm)</th><th>time (s)</th><th>reason</th></tr>";
  for (std::size_t g = 0; g < r.goals.size(); ++g) {
    const auto& G = r.goals[g];
    std::snprintf(buf, sizeof buf,
                  "<tr><td>%zu</td><td>%s</td><td>%d</td><td>%.4f</td><td>%.2f</td><td>%.2f</td><td>%.1f</"
                  "td><td>%s</td></tr>",
                  g + 1, G.reached ? "yes" : "no", G.steps, G.final_error, G.shape_error_mm,
                  G.estimate_error_mm, G.seconds, G.reason.c_str());
    html << buf;
  }
  html << "</table>" << wrench.svg() << err.svg();
  html << "<h2>Shapes: goal (model, identified parameters) against truth</h2>";
  for (std::size_t g = 0; g < r.goals.size(); ++g) {
    const auto& G = r.goals[g];
    for (int view = 0; view < 2; ++view) {
      Plot p("Goal " + std::to_string(g + 1) + (view == 0 ? " (x–y)" : " (x–z)"), "x (m)",
             view == 0 ? "y (m)" : "z (m)");
      auto proj = [&](const std::vector<Point3>& ps) {
        std::vector<std::pair<double, double>> xy;
        xy.reserve(ps.size());
        for (const auto& q : ps) xy.emplace_back(q.x, view == 0 ? q.y : q.z);
        return xy;
      };
      p.add("goal", "#1f77b4", proj(G.goal_shape), true);
      p.add("truth", "#d62728", proj(G.true_shape));
      p.add("estimate", "#2ca02c", proj(G.estimated_shape), true);
      p.equal_axes();
      html << p.svg();
    }
  }
  html << "</body></html>\n";
  std::ofstream out(dir + "/report.html");
  out << html.str();
  if (!out) {
    *error = "cannot write " + dir + "/report.html";
    return false;
  }
  return true;
}

}  // namespace ftwire::cli::demo
