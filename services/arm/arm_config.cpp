#include "arm_config.hpp"

#include "ftwire/control/fusion_config_reader.hpp"

namespace ftwire::arm {
namespace {

/// [x, y, z, qw, qx, qy, qz] (m, unit quaternion) → pose.
geometry::Pose read_offset(const config::Config& s, const std::string& key) {
  const auto v = s.numbers(key, 7, {0, 0, 0, 1, 0, 0, 0});
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > 1e-6)
    throw s.error(key, "quaternion (qw, qx, qy, qz) must have norm 1 (got " + std::to_string(q.norm()) + ")");
  geometry::Pose p = geometry::Pose::Identity();
  p.linear() = q.normalized().toRotationMatrix();
  p.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return p;
}

std::string read_topic(const config::Config& s, const std::string& key, const std::string& fallback) {
  auto t = s.get<std::string>(key, fallback);
  if (t.empty() || t.find_first_of(" \t") != std::string::npos)
    throw s.error(key, "must be a DDS topic name without spaces, e.g. rt/arm/pose (got '" + t + "')");
  return t;
}

}  // namespace

DriverConfig read_driver_config(const config::Config& s) {
  s.allow_only({"type", "target_topic", "base_pose_topic", "second_pose_topic", "frame_id",
                "base_wire_in_tool", "second_wire_in_tool", "position_tolerance", "orientation_tolerance",
                "settle_time", "command_timeout", "pose_timeout", "republish_hz"});
  DriverConfig d;
  d.type = s.get<std::string>("type", d.type);
  if (d.type != "ftwire" && d.type != "pose_stamped")
    throw s.error("type", "must be 'ftwire' or 'pose_stamped' (got '" + d.type + "')");
  d.target_topic = read_topic(s, "target_topic", d.target_topic);
  d.base_pose_topic = read_topic(s, "base_pose_topic", d.base_pose_topic);
  d.second_pose_topic = read_topic(s, "second_pose_topic", d.second_pose_topic);
  if (d.base_pose_topic == d.second_pose_topic)
    throw s.error("second_pose_topic", "must differ from base_pose_topic");
  d.frame_id = s.get<std::string>("frame_id", d.frame_id);
  d.base_wire_in_tool = read_offset(s, "base_wire_in_tool");
  d.second_wire_in_tool = read_offset(s, "second_wire_in_tool");
  d.position_tolerance_m = s.number("position_tolerance", d.position_tolerance_m, 1e-6, 1.0);
  d.orientation_tolerance_rad = s.number("orientation_tolerance", d.orientation_tolerance_rad, 1e-6, 3.14159);
  d.settle_time_s = s.number("settle_time", d.settle_time_s, 0.0, 60.0);
  d.command_timeout_s = s.number("command_timeout", d.command_timeout_s, 0.01, 600.0);
  d.pose_timeout_s = s.number("pose_timeout", d.pose_timeout_s, 0.001, 60.0);
  d.republish_hz = s.number("republish_hz", d.republish_hz, 0.0, 1000.0);
  return d;
}

ArmConfig read_arm_config(const config::Config& s) {
  s.allow_only({"gain",
                "tolerance",
                "waypoint_tolerance",
                "max_steps",
                "samples",
                "max_step_translation",
                "max_step_rotation",
                "workspace_min",
                "workspace_max",
                "workspace_enabled",
                "max_reach",
                "check_stability",
                "stability_recovery",
                "prediction",
                "open_loop_points",
                "stale_timeout",
                "feedback_deadline",
                "command_timeout",
                "command_refresh",
                "settle_timeout",
                "start_timeout",
                "linear_speed",
                "angular_speed",
                "wire_c",
                "wire_length",
                "require_converged_params",
                "model",
                "line_density_kg_m",
                "gravity_world",
                "max_samples",
                "refine_samples",
                "target_resolution",
                "resolution_z",
                "fusion",
                "driver"});
  ArmConfig c;
  auto& k = c.controller;
  k.gain = s.number("gain", k.gain, 1e-6, 1.999);
  k.tolerance = s.number("tolerance", k.tolerance, 1e-9, 100.0);
  k.waypoint_tolerance = s.number("waypoint_tolerance", k.waypoint_tolerance, 1e-9, 100.0);
  k.max_steps = static_cast<int>(s.number("max_steps", k.max_steps, 1, 1e6));
  k.samples = static_cast<int>(s.number("samples", k.samples, 1, 10000));
  k.max_samples = static_cast<int>(s.number("max_samples", k.max_samples, 0, 100000));
  if (k.max_samples != 0 && k.max_samples < k.samples)
    throw s.error("max_samples", "must be 0 (fixed n) or >= samples");
  k.refine_samples = static_cast<int>(s.number("refine_samples", k.refine_samples, 0, 100000));
  if (k.refine_samples != 0 && k.refine_samples < k.samples)
    throw s.error("refine_samples", "must be 0 (off) or >= samples");
  k.target_resolution = s.number("target_resolution", k.target_resolution, 0.0, 100.0);
  k.resolution_z = s.number("resolution_z", k.resolution_z, 0.0, 100.0);
  k.limits.max_translation = s.number("max_step_translation", k.limits.max_translation, 1e-6, 1.0);
  k.limits.max_rotation = s.number("max_step_rotation", k.limits.max_rotation, 1e-6, 3.14159);
  k.workspace.enabled = s.get<bool>("workspace_enabled", k.workspace.enabled);
  const auto lo =
      s.numbers("workspace_min", 3, {k.workspace.min.x(), k.workspace.min.y(), k.workspace.min.z()});
  const auto hi =
      s.numbers("workspace_max", 3, {k.workspace.max.x(), k.workspace.max.y(), k.workspace.max.z()});
  k.workspace.min = Eigen::Vector3d(lo[0], lo[1], lo[2]);
  k.workspace.max = Eigen::Vector3d(hi[0], hi[1], hi[2]);
  if ((k.workspace.min.array() >= k.workspace.max.array()).any()) {
    throw s.error("workspace_max", "must exceed workspace_min on every axis");
  }
  k.max_reach = s.number("max_reach", k.max_reach, 0.01, 1.0);
  k.check_stability = s.get<bool>("check_stability", k.check_stability);
  k.stability_recovery = s.get<bool>("stability_recovery", k.stability_recovery);
  const auto pred = s.get<std::string>("prediction", "linear");
  if (pred == "linear") {
    k.prediction = control::Prediction::kLinear;
  } else if (pred == "shoot") {
    k.prediction = control::Prediction::kShoot;
  } else {
    throw s.error("prediction", "must be 'linear' or 'shoot' (got '" + pred + "')");
  }
  k.open_loop_points = static_cast<int>(s.number("open_loop_points", k.open_loop_points, 2, 10000));
  c.stale_timeout_s = s.number("stale_timeout", c.stale_timeout_s, 0.01, 60.0);
  c.feedback_deadline_s = s.number("feedback_deadline", c.feedback_deadline_s, 0.0, 60.0);
  c.command_timeout_s = s.number("command_timeout", c.command_timeout_s, 0.0, 60.0);
  c.command_refresh_s = s.number("command_refresh", c.command_refresh_s, 0.001, 60.0);
  if (c.command_timeout_s > 0.0 && c.command_refresh_s >= c.command_timeout_s)
    throw s.error("command_refresh",
                  "must be shorter than command_timeout (" + std::to_string(c.command_timeout_s) + " s)");
  c.settle_timeout_s = s.number("settle_timeout", c.settle_timeout_s, 0.01, 600.0);
  c.start_timeout_s = s.number("start_timeout", c.start_timeout_s, 0.01, 600.0);
  c.linear_speed = s.number("linear_speed", c.linear_speed, 0.0, 10.0);
  c.angular_speed = s.number("angular_speed", c.angular_speed, 0.0, 100.0);
  const auto wc = s.numbers("wire_c", 3, {c.wire.c(0), c.wire.c(1), c.wire.c(2)});
  c.wire.c = Eigen::Vector3d(wc[0], wc[1], wc[2]);
  c.wire.L = s.number("wire_length", c.wire.L, 1e-3, 100.0);
  if (auto e = c.wire.validate()) throw s.error("wire_c", *e);
  c.require_converged_params = s.get<bool>("require_converged_params", c.require_converged_params);
  const auto model = s.get<std::string>("model", "rod");
  if (model != "rod" && model != "loaded")
    throw s.error("model", "must be 'rod' or 'loaded' (got '" + model + "')");
  c.line_density_kg_m = s.number("line_density_kg_m", 0.0, 0.0, 1e3);
  if (model == "loaded" && !(c.line_density_kg_m > 0.0))
    throw s.error("line_density_kg_m", "must be > 0 (kg/m) with model 'loaded'");
  if (model == "rod") c.line_density_kg_m = 0.0;
  const auto g =
      s.numbers("gravity_world", 3, {c.gravity_world.x(), c.gravity_world.y(), c.gravity_world.z()});
  c.gravity_world = control::Vec3(g[0], g[1], g[2]);
  if (!c.gravity_world.allFinite() || c.gravity_world.norm() > 1e3)
    throw s.error("gravity_world", "must be finite, |g| <= 1000 m/s²");
  c.fusion = control::read_fusion_config(s.section("fusion"), c.fusion);
  if (auto e = k.validate()) throw s.error("gain", *e);
  c.driver = read_driver_config(s.section("driver"));
  return c;
}

}  // namespace ftwire::arm
