#include "ftwire/sensing/calibration_procedure.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "ftwire/text/csv.hpp"
#include "ftwire/text/one_line.hpp"

namespace ftwire::sensing {

PairBuildResult build_calibration_pairs(const std::vector<CalibrationRecord>& records,
                                        const ModelWrenchFn& fit, const PairBuildOptions& options) {
  PairBuildResult r;
  std::optional<Vec6> previous;
  auto reject = [&](const CalibrationRecord& rec, const std::string& why) {
    ++r.rejected;
    if (r.reasons.size() < options.max_reasons)
      r.reasons.push_back("record " + std::to_string(rec.index) + ": " + why);
  };
  for (const auto& rec : records) {
    if (!rec.raw.allFinite()) {
      reject(rec, "non-finite raw wrench");
      continue;
    }
    // Motion capture loses markers: drop non-finite ones, require enough of the rest.
    std::vector<Vec3> markers;
    markers.reserve(rec.markers.size());
    for (const auto& m : rec.markers)
      if (m.allFinite()) markers.push_back(m);
    if (markers.size() < options.min_markers) {
      reject(rec,
             std::to_string(markers.size()) + " finite markers, need " + std::to_string(options.min_markers));
      continue;
    }
    std::optional<Vec6> seed;
    if (options.seed == PairBuildOptions::Seed::kRaw) seed = rec.raw;
    if (options.seed == PairBuildOptions::Seed::kPrevious) seed = previous;
    const ModelFit f = fit(markers, seed);
    if (!f.ok) {
      reject(rec, "shape fit failed: " + f.error);
      continue;
    }
    if (!f.a.allFinite() || !(f.rms_m <= options.max_fit_rms_m)) {
      reject(rec, "shape fit RMS " + std::to_string(f.rms_m * 1000.0) + " mm above " +
                      std::to_string(options.max_fit_rms_m * 1000.0) + " mm");
      continue;
    }
    previous = f.a;
    r.pairs.push_back({rec.raw, f.a});
  }
  return r;
}

std::optional<std::string> read_calibration_csv(const std::string& path,
                                                std::vector<CalibrationRecord>& out) {
  std::ifstream f(path);
  if (!f) return "calibration csv: cannot read '" + path + "'";
  std::string line;
  if (!std::getline(f, line)) return "calibration csv '" + path + "': empty file";
  const auto header = text::split_csv_row(line);
  const auto col = text::csv_columns(header);
  static const char* kWrench[] = {"tau_x", "tau_y", "tau_z", "f_x", "f_y", "f_z"};
  std::array<std::size_t, 6> wcol{};
  for (std::size_t i = 0; i < 6; ++i) {
    const auto it = col.find(kWrench[i]);
    if (it == col.end()) return "calibration csv '" + path + "': missing column '" + kWrench[i] + "'";
    wcol[i] = it->second;
  }
  const auto mcol = text::indexed_xyz_columns(col, "m");
  if (mcol.empty()) return "calibration csv '" + path + "': no marker columns m0_x, m0_y, m0_z ...";
  const auto sample_col = col.find("sample");
  const auto flags_col = col.find("state_flags");
  std::vector<CalibrationRecord> records;
  std::size_t lineno = 1;
  auto number = [&](const std::vector<std::string>& cells, std::size_t c,
                    double& v) -> std::optional<std::string> {
    if (c >= cells.size())
      return "calibration csv '" + path + "' line " + std::to_string(lineno) + ": missing column '" +
             text::one_line(header[c]) + "'";
    const std::string& s = cells[c];
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (res.ec != std::errc() || res.ptr != s.data() + s.size())
      return "calibration csv '" + path + "' line " + std::to_string(lineno) + ": column '" +
             text::one_line(header[c]) + "' is not a number ('" + text::one_line(s) + "')";
    // NaN is a missing value (a marker out of view, a wrench not yet received); inf is garbage.
    if (std::isinf(v))
      return "calibration csv '" + path + "' line " + std::to_string(lineno) + ": column '" +
             text::one_line(header[c]) + "' is infinite ('" + text::one_line(s) + "')";
    return std::nullopt;
  };
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    // A writer killed in the middle of its last row leaves that row without its line end; its
    // cells may still count and parse (a number cut short), so the missing '\n' is the test.
    if (f.eof())
      return "calibration csv '" + path + "' line " + std::to_string(lineno) +
             ": the last row has no line end (torn row: the writer stopped while writing it)";
    const auto cells = text::split_csv_row(line);
    if (cells.size() != header.size())
      return "calibration csv '" + path + "' line " + std::to_string(lineno) + ": " +
             std::to_string(cells.size()) + " columns, the header has " + std::to_string(header.size()) +
             " (torn or malformed row)";
    CalibrationRecord rec;
    rec.index = static_cast<std::int64_t>(records.size());
    for (std::size_t i = 0; i < 6; ++i)
      if (auto e = number(cells, wcol[i], rec.raw(static_cast<int>(i)))) return e;
    for (const auto& mc : mcol) {
      Vec3 m;
      for (std::size_t d = 0; d < 3; ++d)
        if (auto e = number(cells, mc[d], m(static_cast<int>(d)))) return e;
      rec.markers.push_back(m);
    }
    if (sample_col != col.end()) {
      double idx = 0;
      if (auto e = number(cells, sample_col->second, idx)) return e;
      const auto index = text::exact_integer(idx);
      if (!index)
        return "calibration csv '" + path + "' line " + std::to_string(lineno) +
               ": column 'sample' is not an integer index ('" + text::one_line(cells[sample_col->second]) +
               "')";
      rec.index = *index;
    }
    if (flags_col != col.end()) {
      double fl = 0;
      if (auto e = number(cells, flags_col->second, fl)) return e;
      if (std::isfinite(fl)) {
        if (fl < 0 || fl > 4294967295.0 || std::floor(fl) != fl)
          return "calibration csv '" + path + "' line " + std::to_string(lineno) +
                 ": column 'state_flags' is not a 32-bit flag word ('" + cells[flags_col->second] + "')";
        rec.state_flags = static_cast<std::uint32_t>(fl);
      }
    }
    records.push_back(std::move(rec));
  }
  out = std::move(records);
  return std::nullopt;
}

}  // namespace ftwire::sensing
