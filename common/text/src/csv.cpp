#include "ftwire/text/csv.hpp"

#include <cmath>

namespace ftwire::text {

std::vector<std::string> split_csv_row(std::string_view line) {
  std::vector<std::string> cells;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view cell =
        line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!cell.empty() && (cell.back() == '\r' || cell.back() == ' ' || cell.back() == '\t'))
      cell.remove_suffix(1);
    cells.emplace_back(cell);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

std::map<std::string, std::size_t> csv_columns(const std::vector<std::string>& header) {
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  return col;
}

std::vector<std::array<std::size_t, 3>> indexed_xyz_columns(const std::map<std::string, std::size_t>& columns,
                                                            std::string_view prefix) {
  std::vector<std::array<std::size_t, 3>> out;
  for (std::size_t k = 0;; ++k) {
    std::array<std::size_t, 3> c{};
    for (std::size_t d = 0; d < 3; ++d) {
      // (built with += : GCC 12 -O3 gives a false -Wrestrict on "literal" + std::string)
      std::string name(prefix);
      name += std::to_string(k);
      name += '_';
      name += static_cast<char>('x' + d);
      const auto it = columns.find(name);
      if (it == columns.end()) return out;
      c[d] = it->second;
    }
    out.push_back(c);
  }
}

std::optional<std::int64_t> exact_integer(double v) {
  if (!(std::abs(v) <= 9007199254740992.0) || std::floor(v) != v) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

}  // namespace ftwire::text
