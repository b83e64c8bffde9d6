#include "ftwire/sensing/fault_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftwire/sensing/flags.hpp"

namespace ftwire::sensing {

std::optional<std::string> FaultConfig::validate() const {
  for (int i = 0; i < 6; ++i)
    if (std::isnan(saturation(i)) || saturation(i) <= 0.0) return "faults.saturation values must be > 0";
  if (spike_enabled) {
    if (spike_window != 0 && spike_window < 3)
      return "faults.spike_window must be 0 (off) or >= 3 (got " + std::to_string(spike_window) + ")";
    if (!std::isfinite(spike_threshold) || spike_threshold <= 0.0)
      return "faults.spike_threshold must be > 0";
    if (!spike_floor.allFinite() || (spike_floor.array() < 0.0).any())
      return "faults.spike_floor must be >= 0";
  }
  if (!std::isfinite(stale_timeout_s) || stale_timeout_s <= 0.0) return "faults.stale_timeout_s must be > 0";
  return std::nullopt;
}

FaultDetector::FaultDetector(const FaultConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
  if (config_.spike_enabled && config_.spike_window > 0) {
    window_.resize(static_cast<std::size_t>(config_.spike_window));
    scratch_.resize(window_.size());
  }
}

namespace {
// Median of v[0, n), sorting v in place (the window is short: insertion sort). The upper
// median for an even n.
double median_inplace(double* v, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    const double x = v[i];
    std::size_t j = i;
    for (; j > 0 && v[j - 1] > x; --j) v[j] = v[j - 1];
    v[j] = x;
  }
  return v[n / 2];
}
}  // namespace

std::uint32_t FaultDetector::check(const WrenchSample& s, std::uint8_t& saturated_axes) {
  std::uint32_t flags = 0;
  saturated_axes = 0;
  last_stamp_ns_ = s.stamp_ns;
  has_stamp_ = true;
  if (!s.wrench.allFinite()) return kFlagNonFinite;  // nothing else is meaningful; not windowed

  for (int i = 0; i < 6; ++i)
    if (std::abs(s.wrench(i)) >= config_.saturation(i)) saturated_axes |= static_cast<std::uint8_t>(1u << i);
  if (saturated_axes != 0) flags |= kFlagSaturated;

  if (!window_.empty()) {
    const auto n = static_cast<std::size_t>(count_);
    if (n == window_.size()) {
      double* v = scratch_.data();
      for (int i = 0; i < 6; ++i) {
        for (std::size_t k = 0; k < n; ++k) v[k] = window_[k](i);
        const double med = median_inplace(v, n);
        for (std::size_t k = 0; k < n; ++k) v[k] = std::abs(v[k] - med);
        const double sigma = std::max(1.4826 * median_inplace(v, n), config_.spike_floor(i));
        if (std::abs(s.wrench(i) - med) > config_.spike_threshold * sigma) {
          flags |= kFlagSpike;
          break;
        }
      }
    }
    window_[static_cast<std::size_t>(head_)] = s.wrench;
    head_ = (head_ + 1) % static_cast<int>(window_.size());
    count_ = std::min(count_ + 1, static_cast<int>(window_.size()));
  }
  return flags;
}

bool FaultDetector::is_stale(std::int64_t now_ns) const {
  if (!has_stamp_) return false;  // never started: the driver's stats say why
  return static_cast<double>(now_ns - last_stamp_ns_) > config_.stale_timeout_s * 1e9;
}

}  // namespace ftwire::sensing
