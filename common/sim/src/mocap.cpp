#include "ftwire/sim/mocap.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ftwire::sim {

std::optional<std::string> MocapConfig::validate() const {
  std::ostringstream os;
  if (markers < 1 || markers > 1000) {
    os << "mocap.markers must be in [1, 1000], got " << markers;
    return os.str();
  }
  if (!arc_fractions.empty() && static_cast<int>(arc_fractions.size()) != markers)
    return std::string("mocap.arc_fractions must have one entry per marker");
  for (double f : arc_fractions)
    if (!(f >= 0.0 && f <= 1.0)) return std::string("mocap.arc_fractions must be in [0, 1]");
  if (!(noise_std >= 0.0) || !std::isfinite(noise_std)) return std::string("mocap.noise_std must be >= 0");
  if (!(occlusion_probability >= 0.0 && occlusion_probability <= 1.0))
    return std::string("mocap.occlusion_probability must be in [0, 1]");
  if (!(rate_hz >= 1.0 && rate_hz <= 1000.0)) return std::string("mocap.rate_hz must be in [1, 1000] Hz");
  return std::nullopt;
}

std::vector<double> MocapConfig::fractions() const {
  if (!arc_fractions.empty()) return arc_fractions;
  std::vector<double> f(static_cast<std::size_t>(markers));
  for (int k = 0; k < markers; ++k)
    f[static_cast<std::size_t>(k)] = markers == 1 ? 1.0 : double(k) / (markers - 1);
  return f;
}

Mocap::Mocap(const MocapConfig& config, std::uint64_t seed)
    : config_(config), fractions_(config.fractions()), rng_(seed, 0x30c4ULL) {}

std::int64_t Mocap::period_ns() const {
  return static_cast<std::int64_t>(std::llround(1e9 / config_.rate_hz));
}

std::vector<Vec3> Mocap::true_markers(const std::vector<Vec3>& shape) const {
  std::vector<Vec3> out;
  if (shape.size() < 2) return out;
  const double n = static_cast<double>(shape.size() - 1);
  for (double f : fractions_) {
    const double x = f * n;
    const auto i = static_cast<std::size_t>(std::min(std::floor(x), n - 1));
    const double r = x - static_cast<double>(i);
    out.push_back((1.0 - r) * shape[i] + r * shape[i + 1]);
  }
  return out;
}

MarkerFrame Mocap::sample(const std::vector<Vec3>& shape, const Pose& base_in_world, std::int64_t stamp_ns) {
  MarkerFrame f;
  f.stamp_ns = stamp_ns;
  for (const Vec3& m : true_markers(shape)) {
    const bool occluded = rng_.bernoulli(config_.occlusion_probability);
    Vec3 noise;
    for (int i = 0; i < 3; ++i) noise(i) = rng_.normal(0.0, config_.noise_std);
    if (!occluded) f.points.push_back(base_in_world * m + noise);
  }
  if (config_.shuffle) {
    for (std::size_t i = f.points.size(); i > 1; --i) std::swap(f.points[i - 1], f.points[rng_.below(i)]);
  }
  return f;
}

}  // namespace ftwire::sim
