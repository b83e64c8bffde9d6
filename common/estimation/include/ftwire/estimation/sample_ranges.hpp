#pragma once
/// @file Selection of recording samples by index (`--range` of `ftwire estimate` and
/// `ftwire calibrate-shape`): "FIRST:LAST" (inclusive), several joined by commas, e.g.
/// "0:150,302:754" (train on all but a held-out block). Indices are a recording's `sample` column.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ftwire::estimation {

class SampleRanges {
 public:
  /// Every index.
  SampleRanges() = default;
  /// Parses `text` ("" = every index). Returns a one-line error for anything else than
  /// comma-separated FIRST:LAST pairs of integers with FIRST <= LAST.
  static std::optional<std::string> parse(const std::string& text, SampleRanges& out);
  [[nodiscard]] bool contains(std::int64_t index) const;
  [[nodiscard]] bool all() const { return ranges_.empty(); }

 private:
  std::vector<std::pair<std::int64_t, std::int64_t>> ranges_;
};

}  // namespace ftwire::estimation
