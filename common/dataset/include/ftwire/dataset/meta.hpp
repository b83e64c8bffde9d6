#pragma once
/// @file meta.json beside samples.csv: what the numbers are (frames, units, column groups), where
/// they came from (source, ftwire version, time), and the wire's parameters. Written when the
/// recording starts and again when it ends (replaced atomically: write to a temporary file, then
/// rename), so a recording killed at any moment has a readable meta.json.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "ftwire/dataset/row_layout.hpp"

namespace ftwire::dataset {

/// The fixed part (format, frames, units, columns of `layout`, version) merged with `fields`
/// (source, wire, counts…; caller's keys win).
nlohmann::ordered_json make_meta(const Layout& layout, const nlohmann::ordered_json& fields);

/// Writes `meta` to `dir`/meta.json atomically. One-line error on failure.
[[nodiscard]] std::optional<std::string> write_meta(const std::string& dir,
                                                    const nlohmann::ordered_json& meta);

}  // namespace ftwire::dataset
