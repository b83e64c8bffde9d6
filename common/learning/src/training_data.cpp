#include "ftwire/learning/training_data.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "ftwire/sensing/calibration_procedure.hpp"
#include "ftwire/text/csv.hpp"
#include "ftwire/text/one_line.hpp"

namespace ftwire::learning {
namespace {

bool parse_cell(const std::string& s, double& v) {
  if (s == "nan" || s == "NaN") {
    v = std::nan("");
    return true;
  }
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::optional<std::string> read_curve_points(const std::string& path,
                                             std::map<std::int64_t, std::vector<Vec3>>& out) {
  std::ifstream f(path);
  if (!f) return "'" + path + "': cannot read";
  std::string line;
  if (!std::getline(f, line)) return "'" + path + "': empty file";
  const auto header = text::split_csv_row(line);
  const auto col = text::csv_columns(header);
  const auto sample = col.find("sample");
  if (sample == col.end()) return "'" + path + "': missing column 'sample'";
  std::vector<std::size_t> pc;  // x, y, z column of each point
  for (const auto& xyz : text::indexed_xyz_columns(col, "p")) pc.insert(pc.end(), xyz.begin(), xyz.end());
  if (pc.size() < 6) return "'" + path + "': no curve point columns p0_x, p0_y, p0_z, p1_x ... (the targets)";
  std::size_t lineno = 1;
  out.clear();
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = text::split_csv_row(line);
    const std::string where = "'" + path + "' line " + std::to_string(lineno) + ": ";
    if (cells.size() != header.size())
      return where + std::to_string(cells.size()) + " columns, the header has " +
             std::to_string(header.size()) + " (torn or malformed row)";
    double idx = 0;
    const auto index = parse_cell(cells[sample->second], idx) ? text::exact_integer(idx) : std::nullopt;
    if (!index)
      return where + "column 'sample' is not an integer ('" + text::one_line(cells[sample->second]) + "')";
    std::vector<Vec3> pts(pc.size() / 3);
    for (std::size_t i = 0; i < pc.size(); ++i)
      if (!parse_cell(cells[pc[i]], pts[i / 3](static_cast<int>(i % 3))))
        return where + "column '" + text::one_line(header[pc[i]]) + "' is not a number ('" +
               text::one_line(cells[pc[i]]) + "')";
    out[*index] = std::move(pts);
  }
  return std::nullopt;
}

std::optional<std::string> read_gripper_poses(const std::string& path, const std::string& prefix,
                                              std::map<std::int64_t, geometry::Pose>& out) {
  std::ifstream f(path);
  if (!f) return "'" + path + "': cannot read";
  std::string line;
  if (!std::getline(f, line)) return "'" + path + "': empty file";
  const auto header = text::split_csv_row(line);
  const auto col = text::csv_columns(header);
  const auto sample = col.find("sample");
  if (sample == col.end()) return "'" + path + "': missing column 'sample'";
  std::array<std::size_t, 7> pc{};  // x, y, z, qw, qx, qy, qz
  const std::array<const char*, 7> names = {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto c = col.find(prefix + names[i]);
    if (c == col.end())
      return "'" + path + "': no gripper pose column '" + prefix + names[i] + "' (" + prefix + "_x.." +
             prefix + "_qz: a recording without the arm state, e.g. shared/data, cannot train lambda)";
    pc[i] = c->second;
  }
  std::size_t lineno = 1;
  out.clear();
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = text::split_csv_row(line);
    const std::string where = "'" + path + "' line " + std::to_string(lineno) + ": ";
    if (cells.size() != header.size())
      return where + std::to_string(cells.size()) + " columns, the header has " +
             std::to_string(header.size()) + " (torn or malformed row)";
    double idx = 0;
    const auto index = parse_cell(cells[sample->second], idx) ? text::exact_integer(idx) : std::nullopt;
    if (!index)
      return where + "column 'sample' is not an integer ('" + text::one_line(cells[sample->second]) + "')";
    std::array<double, 7> v{};
    for (std::size_t i = 0; i < pc.size(); ++i)
      if (!parse_cell(cells[pc[i]], v[i]))
        return where + "column '" + text::one_line(header[pc[i]]) + "' is not a number ('" +
               text::one_line(cells[pc[i]]) + "')";
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    geometry::Pose b = geometry::Pose::Identity();
    const double qn = q.norm();
    if (qn > 0.5 && qn < 1.5) {  // a unit quaternion up to rounding (normalised); else none
      b.linear() = q.normalized().toRotationMatrix();
    } else {
      b.linear().setConstant(std::nan(""));
    }
    b.translation() = geometry::Vec3(v[0], v[1], v[2]);
    out[*index] = b;
  }
  return std::nullopt;
}

std::optional<std::string> build_pose_training_set(const std::string& csv,
                                                   const estimation::SampleRanges& range,
                                                   const sensing::Calibration* calibration,
                                                   const std::string& pose_prefix, TrainingSet& out,
                                                   TrainingSetInfo& info) {
  std::map<std::int64_t, geometry::Pose> poses;
  if (auto e = read_gripper_poses(csv, pose_prefix, poses)) return e;
  std::vector<sensing::CalibrationRecord> records;
  if (auto e = sensing::read_calibration_csv(csv, records)) return e;
  out = TrainingSet{};
  info = TrainingSetInfo{};
  auto skip = [&info](std::int64_t i, const std::string& why) {
    info.skipped.push_back("sample " + std::to_string(i) + ": " + why);
  };
  for (const auto& rec : records) {
    if (!range.contains(rec.index)) continue;
    const auto b = poses.find(rec.index);
    if (b == poses.end()) {
      skip(rec.index, "no gripper pose");
      continue;
    }
    const Vec6 a = calibration != nullptr ? calibration->apply(rec.raw) : rec.raw;
    if (!a.allFinite()) {
      skip(rec.index, "wrench (calibrated) is not finite");
      continue;
    }
    if (!b->second.matrix().allFinite()) {
      skip(rec.index, "gripper pose not finite (or not a unit quaternion)");
      continue;
    }
    out.a.push_back(a);
    out.poses.push_back(b->second);
    info.samples.push_back(rec.index);
  }
  if (out.a.empty()) return "'" + csv + "': no usable sample in the range";
  return std::nullopt;
}

std::optional<std::string> build_training_set(const std::string& csv, const estimation::SampleRanges& range,
                                              const sensing::Calibration* calibration,
                                              estimation::ShapeBackend* physics, TrainingSet& out,
                                              TrainingSetInfo& info) {
  std::vector<sensing::CalibrationRecord> records;
  if (auto e = sensing::read_calibration_csv(csv, records)) return e;
  std::map<std::int64_t, std::vector<Vec3>> curves;
  if (auto e = read_curve_points(csv, curves)) return e;
  out = TrainingSet{};
  info = TrainingSetInfo{};
  auto skip = [&info](std::int64_t i, const std::string& why) {
    info.skipped.push_back("sample " + std::to_string(i) + ": " + why);
  };
  for (const auto& rec : records) {
    if (!range.contains(rec.index)) continue;
    const auto c = curves.find(rec.index);
    if (c == curves.end()) {
      skip(rec.index, "no curve points");
      continue;
    }
    const Vec6 a = calibration != nullptr ? calibration->apply(rec.raw) : rec.raw;
    if (!a.allFinite()) {
      skip(rec.index, "wrench (calibrated) is not finite");
      continue;
    }
    bool finite = true;
    for (const auto& p : c->second) finite = finite && p.allFinite();
    if (!finite) {
      skip(rec.index, "curve points not finite");
      continue;
    }
    if (physics != nullptr) {
      estimation::ShapeEstimate s = physics->estimate(a);
      if (!s.ok || s.points.size() != c->second.size()) {
        skip(rec.index, "physics shape: " + (s.ok ? std::string("wrong point count") : s.error));
        continue;
      }
      out.physics.push_back(std::move(s.points));
    }
    out.a.push_back(a);
    out.shapes.push_back(c->second);
    out.markers.push_back(rec.markers);
    info.samples.push_back(rec.index);
  }
  if (out.a.empty()) return "'" + csv + "': no usable sample in the range";
  return std::nullopt;
}

std::optional<std::string> check_calibration(const nlohmann::json& meta, const std::string& calibration) {
  const nlohmann::json& cal = meta.contains("calibration") ? meta["calibration"] : nlohmann::json(nullptr);
  if (!cal.is_object()) {
    if (calibration.empty()) return std::nullopt;
    return "--calibration: the model was trained on the uncalibrated wrench (leave it out)";
  }
  const std::string file = cal.value("file", "?");
  if (calibration.empty())
    return "the model was trained on the wrench calibrated by '" + file + "': pass --calibration";
  const auto hash = hash_file(calibration);
  if (!hash) return "--calibration: cannot read '" + calibration + "'";
  if (*hash != cal.value("hash", ""))
    return "--calibration: '" + calibration + "' differs from the model's training calibration '" + file +
           "'";
  return std::nullopt;
}

std::optional<std::string> hash_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return std::nullopt;
  std::uint64_t h = 1469598103934665603ULL;
  for (std::istreambuf_iterator<char> it(f), end; it != end; ++it) {
    h ^= static_cast<unsigned char>(*it);
    h *= 1099511628211ULL;
  }
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

}  // namespace ftwire::learning
