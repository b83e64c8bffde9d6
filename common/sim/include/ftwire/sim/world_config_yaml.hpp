#pragma once
/// @file YAML loader for WorldConfig. Every error is one line naming the key, e.g.
/// "sim.yaml: sensor.noise_std: expected a list of 6 numbers" or "sim.yaml: unknown key 'arm.speed'".
///
/// ```yaml
/// seed: 7
/// wire: {preset: nitinol-2mm-820}          # or c: [3], L, rho_a, u_rest: [3], radius (override the preset)
/// gravity: [0, 0, -9.80665]                # world, m/s²
/// base: {position: [0, 0, 1], rpy: [0, 0, 0]}   # base wire frame in the world (or matrix: 4×4 rows)
/// initial_b: {position: [0.5, 0, 0], rpy: [0, 0, 0]}  # or initial_a: [6]
/// rod_steps: 200
/// truth_points: 41
/// continuation: {max_rotation: 0.05, max_translation: 0.01, max_halvings: 6, jump_tolerance: 0.25,
///                tolerance: 1e-10, random_starts: 12}
/// sensor: {rate_hz: 100, noise_std: [6], bias: [6], drift_std: [6], quadratic: [6], range: [6],
///          spike_probability: 1e-4, spike_std: [6], gripper_mass: 0.35, gripper_cog: [3],
///          wire_in_sensor: {position: [3], rpy: [3]}, cross_talk: 6×6 rows, calibration: false}
/// mocap: {markers: 11, arc_fractions: [..], noise_std: 0.0002, occlusion_probability: 0.02,
///         rate_hz: 100, shuffle: true}
/// arm: {max_linear_speed: 0.05, max_angular_speed: 0.5, position_noise_std: 0.01,
///       rotation_noise_std_deg: 3, workspace_min: [3], workspace_max: [3], max_reach: 0.98}
/// contact: {preload: 0.05, stiffness: 200, max_force: 2, margin: 0}
/// ```
/// Rotations: rpy (rad), R = Rz(yaw)·Ry(pitch)·Rx(roll). Vectors torque first where 6-long.
#include <stdexcept>
#include <string>

#include "ftwire/sim/world.hpp"

namespace ftwire::sim {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads a config file. @throws ConfigError (one line, "<path>: <key>: <what>").
WorldConfig load_world_config(const std::string& path);
/// Same from YAML text; `source` names it in messages.
WorldConfig parse_world_config(const std::string& yaml_text, const std::string& source = "<string>");

}  // namespace ftwire::sim
