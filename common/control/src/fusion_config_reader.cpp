#include "ftwire/control/fusion_config_reader.hpp"

namespace ftwire::control {

FusionConfig read_fusion_config(const config::Config& s, const FusionConfig& defaults) {
  s.allow_only(
      {"enabled", "pose_std_m", "pose_std_rad", "sample_std", "track_bias", "bias_std", "drift_std"});
  FusionConfig f = defaults;
  f.enabled = s.get<bool>("enabled", f.enabled);
  f.pose_std_m = s.number("pose_std_m", f.pose_std_m, 1e-9, 10.0);
  f.pose_std_rad = s.number("pose_std_rad", f.pose_std_rad, 1e-9, 10.0);
  const auto sd = s.numbers(
      "sample_std", 6,
      {f.sample_std(0), f.sample_std(1), f.sample_std(2), f.sample_std(3), f.sample_std(4), f.sample_std(5)});
  for (int i = 0; i < 6; ++i) f.sample_std(i) = sd[static_cast<std::size_t>(i)];
  f.track_bias = s.get<bool>("track_bias", f.track_bias);
  const auto six = [&](const char* key, Vec6& v) {
    const auto x = s.numbers(key, 6, {v(0), v(1), v(2), v(3), v(4), v(5)});
    for (int i = 0; i < 6; ++i) v(i) = x[static_cast<std::size_t>(i)];
  };
  six("bias_std", f.bias_std);
  six("drift_std", f.drift_std);
  if (auto e = f.validate()) throw s.error("sample_std", *e);
  return f;
}

}  // namespace ftwire::control
