#pragma once
/// @file Reads a `fusion:` section (ftwire-arm and ftwire-shape use the same one):
///
/// ```yaml
/// fusion: {enabled: true, pose_std_m: 0.002, pose_std_rad: 0.01,
///          sample_std: [0.002, 0.002, 0.002, 0.05, 0.05, 0.05],   # N·m ×3, N ×3, per sample
///          track_bias: true, bias_std: [6], drift_std: [6]}       # N·m, N; per √s
/// ```
#include "ftwire/config/config.hpp"
#include "ftwire/control/fused_feedback.hpp"

namespace ftwire::control {

/// The section's values over `defaults`; throws config::ConfigError naming the key.
FusionConfig read_fusion_config(const config::Config& section, const FusionConfig& defaults = {});

}  // namespace ftwire::control
