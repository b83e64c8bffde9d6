#include "ftwire/identification/csv.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <string_view>

#include "ftwire/text/one_line.hpp"

namespace ftwire::identification {
namespace {

constexpr int kFields = 14;
constexpr std::array<const char*, kFields> kNames{"t",    "tau_x", "tau_y", "tau_z", "f_x",  "f_y",  "f_z",
                                                  "b_px", "b_py",  "b_pz",  "b_qx",  "b_qy", "b_qz", "b_qw"};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

CsvReadResult read_samples_csv(std::istream& in, const std::string& source) {
  CsvReadResult res;
  auto fail = [&](int line, const std::string& why) {
    res.ok = false;
    res.error = text::one_line(source + ":" + std::to_string(line) + ": " + why);
    res.samples.clear();
    return res;
  };
  std::string raw;
  int line_no = 0;
  bool header_seen = false;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const std::vector<std::string_view> f = split(line);
    if (!header_seen) {
      bool match = static_cast<int>(f.size()) == kFields;
      for (int i = 0; match && i < kFields; ++i)
        match = f[static_cast<std::size_t>(i)] == kNames[static_cast<std::size_t>(i)];
      if (!match) return fail(line_no, std::string("expected header '") + kCsvHeader + "'");
      header_seen = true;
      continue;
    }
    if (static_cast<int>(f.size()) != kFields) {
      return fail(line_no,
                  "expected " + std::to_string(kFields) + " fields, got " + std::to_string(f.size()));
    }
    std::array<double, kFields> v{};
    for (int i = 0; i < kFields; ++i) {
      const std::string_view s = f[static_cast<std::size_t>(i)];
      double x = 0.0;
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
      if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
        return fail(line_no, std::string("field '") + kNames[static_cast<std::size_t>(i)] +
                                 "': not a number: '" + std::string(s) + "'");
      }
      if (!std::isfinite(x)) {
        return fail(line_no, std::string("field '") + kNames[static_cast<std::size_t>(i)] + "': not finite");
      }
      v[static_cast<std::size_t>(i)] = x;
    }
    Eigen::Quaterniond q(v[13], v[10], v[11], v[12]);  // (w, x, y, z)
    const double n = q.norm();
    if (std::abs(n - 1.0) > 1e-3) {
      std::ostringstream os;
      os << "quaternion (b_qx, b_qy, b_qz, b_qw) has norm " << n << ", expected 1";
      return fail(line_no, os.str());
    }
    q.normalize();
    Sample s;
    s.t = v[0];
    for (int i = 0; i < 6; ++i) s.a[i] = v[static_cast<std::size_t>(i) + 1];
    s.b = Pose::Identity();
    s.b.linear() = q.toRotationMatrix();
    s.b.translation() = Vec3(v[7], v[8], v[9]);
    if (!res.samples.empty() && s.t < res.samples.back().t) {
      std::ostringstream os;
      os << "time goes backwards (t = " << s.t << " s after " << res.samples.back().t << " s)";
      return fail(line_no, os.str());
    }
    res.samples.push_back(s);
  }
  if (!header_seen)
    return fail(line_no + 1, std::string("empty input: expected header '") + kCsvHeader + "'");
  if (res.samples.empty()) return fail(line_no + 1, "no samples after the header");
  res.ok = true;
  return res;
}

CsvReadResult read_samples_csv_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    CsvReadResult res;
    res.error = path + ": cannot open";
    return res;
  }
  return read_samples_csv(in, path);
}

void write_samples_csv(std::ostream& out, const std::vector<Sample>& samples) {
  const auto old_prec = out.precision(std::numeric_limits<double>::max_digits10);
  out << kCsvHeader << '\n';
  for (const Sample& s : samples) {
    const Eigen::Quaterniond q(s.b.linear());
    out << s.t;
    for (int i = 0; i < 6; ++i) out << ',' << s.a[i];
    const Vec3 p = s.b.translation();
    out << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.x() << ',' << q.y() << ',' << q.z() << ','
        << q.w() << '\n';
  }
  out.precision(old_prec);
}

}  // namespace ftwire::identification
