#pragma once
/// @file The demo's record and its outputs: summary.json and a self-contained report.html with
/// SVG plots (wrench over time, control error over time, goal and true shapes per goal).
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ftwire::cli::demo {

struct Point3 {
  double x = 0, y = 0, z = 0;
};

struct GoalRecord {
  std::array<double, 6> a_goal{};       ///< goal wire state (N·m, N), base wire frame
  std::vector<Point3> goal_shape;       ///< model shape of a_goal with the identified parameters (m)
  std::vector<Point3> true_shape;       ///< simulator ground truth at the end (m)
  std::vector<Point3> estimated_shape;  ///< ftwire-shape's estimate at the end (m)
  double shape_error_mm = 0.0;          ///< RMS distance true ↔ goal shape, corresponding points
  double estimate_error_mm = 0.0;       ///< RMS distance true ↔ estimated shape
  double final_error = 0.0;             ///< ‖a_goal − ã‖ normalised, as reported by ftwire-arm
  int steps = 0;
  bool reached = false;
  std::string reason;
  double seconds = 0.0;
};

struct Sample {
  double t = 0.0;  ///< s since the demo started
  std::array<double, 6> a{};
};

struct ErrorSample {
  double t = 0.0;
  double error = 0.0;  ///< normalised A metric
  int goal = 0;
};

struct Record {
  std::string preset;
  std::uint64_t seed = 0;
  int domain = 0;
  bool quick = false;
  bool secure = false;  ///< DDS Security on (every process authenticated, topics encrypted)
  std::array<double, 3> c_true{}, c_identified{}, sigma_c{};
  double L_true = 0, L_identified = 0, sigma_L = 0;
  bool identified = false;
  bool converged = false;
  double identify_seconds = 0.0;
  std::vector<GoalRecord> goals;
  std::vector<Sample> wrench;
  std::vector<ErrorSample> errors;
  double seconds = 0.0;
  bool passed = false;
  std::string failure;  ///< why not passed (empty when passed)
  double shape_threshold_mm = 0.0;
  double estimate_threshold_mm = 0.0;  ///< live estimate error gate at the goals, mm (0 = not gated)
  double param_threshold = 0.0;
};

nlohmann::json to_json(const Record& r);
/// Writes summary.json and report.html into `dir`; returns false with a reason on I/O errors.
bool write_outputs(const Record& r, const std::string& dir, std::string* error);

}  // namespace ftwire::cli::demo
