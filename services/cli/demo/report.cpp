#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "demo/svg_plot.hpp"

namespace ftwire::cli::demo {
namespace {

nlohmann::json points_json(const std::vector<Point3>& ps) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& p : ps) j.push_back({p.x, p.y, p.z});
  return j;
}

using Plot = SvgPlot;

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
