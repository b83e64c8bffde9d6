#pragma once
/// @file A CSV file of numbers with a header line, as columns by name: what the recording layout
/// (`ftwire record`, `ftwire dataset`) writes. For tests that check written files cell by cell;
/// a cell that is not a number ("nan" included) reads as NaN.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace ftwire::test {

struct CsvTable {
  std::map<std::string, std::size_t> col;  ///< column index by header name
  std::vector<std::vector<double>> rows;
  /// Row r's value in column `name` (throws std::out_of_range for an unknown name or a short row).
  [[nodiscard]] double at(std::size_t r, const std::string& name) const { return rows[r].at(col.at(name)); }
  /// Every row's value in column `name` (throws std::out_of_range for an unknown name).
  [[nodiscard]] std::vector<double> column(const std::string& name) const {
    const std::size_t c = col.at(name);
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(c < r.size() ? r[c] : NAN);
    return v;
  }
};

/// Reads `path` (empty table when it cannot be opened).
inline CsvTable read_csv_table(const std::string& path) {
  CsvTable t;
  std::ifstream f(path);
  std::string line, cell;
  std::getline(f, line);
  std::stringstream hs(line);
  for (std::size_t i = 0; std::getline(hs, cell, ','); ++i) t.col[cell] = i;
  while (std::getline(f, line)) {
    std::vector<double> r;
    std::stringstream ss(line);
    while (std::getline(ss, cell, ',')) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      r.push_back(end != cell.c_str() ? v : NAN);
    }
    t.rows.push_back(std::move(r));
  }
  return t;
}

}  // namespace ftwire::test
