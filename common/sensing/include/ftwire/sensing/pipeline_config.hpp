#pragma once
/// @file YAML → PipelineConfig. Every error is one line naming the key, e.g.
/// "sensing config: key 'filter.cutoff_hz': must be in (0, 49) (got 80)". Unknown keys are
/// errors (a typo must not silently fall back to a default).
///
/// Layout (every section and key optional; defaults as in the structs):
///   tare:        { samples: 100, bias: [6] }
///   gravity:     { enabled: true, mass_kg: 0.3, cog_m: [3], gravity_mps2: [0, 0, -9.80665] }
///   frame:       { preset: identity | reference_hardware,
///                  rotation_matrix: [[3],[3],[3]] | rotation_quat_wxyz: [4] | rotation_rpy_rad: [3],
///                  offset_m: [3] }            # sensor origin in the wire frame
///   calibration: { type: none | linear | file, gain: [[6] x 6], offset: [6], file: path }
///   filter:      { type: none | first_order | butterworth2, cutoff_hz: 20, rate_hz: 100 }
///   faults:      { saturation: [6] | number, spike_enabled: true, spike_window: 7,
///                  spike_threshold: 8, spike_floor: [6], stale_timeout_s: 0.1 }
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>

#include "ftwire/sensing/pipeline.hpp"

namespace ftwire::sensing {

/// Parses `node` (the sensing section) into `out` (starting from defaults). `base_dir`
/// resolves a relative calibration.file. Returns the error line, nothing on success.
std::optional<std::string> parse_pipeline_config(const YAML::Node& node, PipelineConfig& out,
                                                 const std::string& base_dir = ".");
/// Same from YAML text.
std::optional<std::string> parse_pipeline_config_string(const std::string& yaml, PipelineConfig& out);
/// Same from a file; a relative calibration.file is taken relative to the file's folder.
std::optional<std::string> load_pipeline_config_file(const std::string& path, PipelineConfig& out);

}  // namespace ftwire::sensing
