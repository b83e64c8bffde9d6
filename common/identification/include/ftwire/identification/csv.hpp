#pragma once
/// @file Recorded samples as CSV, the layout `ftwire record` writes and `identify --from` reads:
///
///     t,tau_x,tau_y,tau_z,f_x,f_y,f_z,b_px,b_py,b_pz,b_qx,b_qy,b_qz,b_qw
///
/// One sample per row in time order: t in s; the wire state ã (N·m, N, base wire frame); b̃ as
/// position (m) and unit quaternion (x, y, z, w) of the second gripper's wire frame in the base
/// wire frame. Blank lines and lines starting with '#' are ignored; CRLF is accepted.
#include <iosfwd>
#include <string>
#include <vector>

#include "ftwire/identification/sample.hpp"

namespace ftwire::identification {

/// The required header line.
inline constexpr const char* kCsvHeader =
    "t,tau_x,tau_y,tau_z,f_x,f_y,f_z,b_px,b_py,b_pz,b_qx,b_qy,b_qz,b_qw";

struct CsvReadResult {
  bool ok = false;
  /// "<source>:<line>: <reason>" for the first problem (line numbers 1-based, header = 1).
  std::string error;
  std::vector<Sample> samples;
};

/// Parses CSV text. Errors: missing/different header, wrong field count, a field that is not a
/// finite number, a quaternion whose norm is not 1 ± 1e-3 (accepted ones are normalised), time
/// going backwards, no samples. `source` names the input in messages.
CsvReadResult read_samples_csv(std::istream& in, const std::string& source = "<input>");
/// Opens and parses a file (error "<path>: cannot open" if it cannot be read).
CsvReadResult read_samples_csv_file(const std::string& path);

/// Writes the header and one row per sample with round-trip precision.
void write_samples_csv(std::ostream& out, const std::vector<Sample>& samples);

}  // namespace ftwire::identification
