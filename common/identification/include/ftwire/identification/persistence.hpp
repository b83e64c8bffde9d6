#pragma once
/// @file Estimator state ↔ JSON file, so the service keeps its estimate across restarts.
///
/// The file holds the configuration, the samples, the swarm, the generator state and the last
/// two estimates; a restored Estimator continues exactly as the saved one would have (same next
/// update bit for bit). Doubles are written with round-trip precision. Format:
/// {"format":"ftwire-identification-state","version":1, ...}.
#include <filesystem>
#include <optional>
#include <string>

#include "ftwire/identification/estimator.hpp"

namespace ftwire::identification {

/// Writes the state atomically (temporary file in the same folder, then rename), so a crash
/// mid-write leaves the previous file intact. Returns an error message or nothing.
std::optional<std::string> save_state(const Estimator& estimator, const std::filesystem::path& file);

struct LoadResult {
  std::optional<Estimator> estimator;  ///< set on success
  std::string error;                   ///< one line on failure ("<file>: <reason>")
};
/// Reads a state written by save_state(). Never throws.
LoadResult load_state(const std::filesystem::path& file);

/// The JSON text of a state / parse back (used by save_state/load_state; exposed for tests and
/// for a service that stores the state elsewhere). from_json_text throws std::runtime_error.
std::string to_json_text(const EstimatorState& state);
EstimatorState from_json_text(const std::string& text);

/// JSON text of an EstimatorConfig / parse back (all fields optional on input, defaults kept).
/// Lets a service or the CLI take the estimator's configuration from a file.
std::string config_to_json_text(const EstimatorConfig& config);
EstimatorConfig config_from_json_text(const std::string& text);

}  // namespace ftwire::identification
