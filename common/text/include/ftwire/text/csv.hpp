#pragma once
/// @file The comma-separated rows of ftwire's recordings (shared/data layout, `ftwire record`):
/// one split of a row into cells and one lookup of the indexed x/y/z column triples (markers
/// m<k>_x, m<k>_y, m<k>_z; curve points p<k>_…), so that every reader agrees on both.
#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ftwire::text {

/// The cells of one row, split at every comma; a trailing CR (CRLF files) and trailing blanks of
/// each cell are dropped, and a row ending in a comma has an empty last cell (so a torn or
/// malformed row shows as a wrong cell count, never as a shifted column).
std::vector<std::string> split_csv_row(std::string_view line);

/// Column index of each header name (the later of two equal names wins).
std::map<std::string, std::size_t> csv_columns(const std::vector<std::string>& header);

/// Columns (x, y, z) of <prefix>0_x … <prefix>0_z, <prefix>1_x …, in order, up to the first k
/// whose three columns are not all present.
std::vector<std::array<std::size_t, 3>> indexed_xyz_columns(const std::map<std::string, std::size_t>& columns,
                                                            std::string_view prefix);

/// `v` as an integer index (a `sample` column) when it is integral and a double holds it exactly
/// (|v| ≤ 2^53); nothing otherwise (NaN, ±inf, 2.5, 1e30: casting those is undefined behaviour).
std::optional<std::int64_t> exact_integer(double v);

}  // namespace ftwire::text
