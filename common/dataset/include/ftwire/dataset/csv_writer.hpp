#pragma once
/// @file samples.csv writer: the header at open, then one complete line per row handed to the
/// kernel with a single write(2) as soon as it is given (no user-space buffering), so a Ctrl-C,
/// SIGTERM or crash of the writer loses no row it was given. Only a kill in the middle of that
/// one write can leave a torn last line; it lacks the line end, and
/// sensing::read_calibration_csv refuses it. Numbers: shortest round-trip decimal (std::to_chars),
/// NaN as `nan`.
#include <optional>
#include <string>
#include <vector>

namespace ftwire::dataset {

class CsvWriter {
 public:
  CsvWriter() = default;
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// Creates `path` (refused if it exists: a recording is never overwritten) and writes the
  /// header. One-line error on failure.
  [[nodiscard]] std::optional<std::string> open(const std::string& path,
                                                const std::vector<std::string>& header);
  /// Appends one row (its size must be the header's). One-line error on failure.
  [[nodiscard]] std::optional<std::string> write(const std::vector<double>& row);
  void close();
  [[nodiscard]] std::size_t rows() const { return rows_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  [[nodiscard]] std::optional<std::string> write_all(const std::string& line);
  int fd_ = -1;
  std::size_t columns_ = 0;
  std::size_t rows_ = 0;
  std::string path_;
  std::string line_;
};

/// Creates directory `dir` (and parents) if needed; one-line error if it cannot, or if
/// `dir`/samples.csv already exists.
[[nodiscard]] std::optional<std::string> prepare_output_dir(const std::string& dir);

}  // namespace ftwire::dataset
