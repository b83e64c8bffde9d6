#include "ftwire/control/wrench_averager.hpp"

#include <algorithm>
#include <cmath>

namespace ftwire::control {

WrenchAverager::WrenchAverager(int n) {
  rule_.samples = std::max(1, n);
  rule_.max_samples = rule_.samples;
  samples_.reserve(static_cast<std::size_t>(rule_.samples));
}

WrenchAverager::WrenchAverager(const AveragingRule& rule) : rule_(rule) {
  rule_.samples = std::max(1, rule_.samples);
  rule_.max_samples = std::max(rule_.max_samples, rule_.samples);
}

bool WrenchAverager::add(const Vec6& a) {
  if (!a.allFinite()) return false;
  if (complete_) return true;
  samples_.push_back(a);
  const int n = count();
  if (n < rule_.samples) return true;
  const bool adaptive = rule_.max_samples > rule_.samples && rule_.target_resolution > 0.0;
  if (!adaptive || n >= rule_.max_samples) {
    complete_ = true;
  } else if (const auto cov = covariance_now()) {
    complete_ = normalised_trace(*cov) <= rule_.target_resolution * rule_.target_resolution;
  }
  return true;
}

void WrenchAverager::reset() {
  samples_.clear();
  complete_ = false;
}

std::optional<Vec6> WrenchAverager::mean() const {
  if (!complete_) return std::nullopt;
  Vec6 sum = Vec6::Zero();
  for (const auto& a : samples_) sum += a;
  return Vec6(sum / static_cast<double>(samples_.size()));
}

std::optional<Mat6> WrenchAverager::covariance_now() const {
  const std::size_t n = samples_.size();
  if (n < 3) return std::nullopt;
  Vec6 mean = Vec6::Zero();
  for (const auto& a : samples_) mean += a;
  mean /= static_cast<double>(n);
  Mat6 c = Mat6::Zero();
  Vec6 lag = Vec6::Zero();  // Σ d_k ⊙ d_{k+1}
  for (std::size_t k = 0; k < n; ++k) {
    const Vec6 d = samples_[k] - mean;
    c += d * d.transpose();
    if (k + 1 < n) lag += d.cwiseProduct(samples_[k + 1] - mean);
  }
  Vec6 inflation;
  for (int i = 0; i < 6; ++i) {
    // Lag-1 estimate with its small-sample bias removed (E[ρ̂] ≈ ρ − (1 + 3ρ)/n, Marriott–Pope).
    const double raw = c(i, i) > 0.0 ? lag(i) / c(i, i) : 0.0;
    const double rho = std::clamp(raw + (1.0 + 3.0 * raw) / static_cast<double>(n), 0.0, 0.95);
    inflation(i) = std::sqrt((1.0 + rho) / (1.0 - rho));
  }
  c /= static_cast<double>(n - 1);  // sample covariance of one sample
  return Mat6(inflation.asDiagonal() * c * inflation.asDiagonal() / static_cast<double>(n));
}

std::optional<std::pair<Vec6, Mat6>> WrenchAverager::so_far() const {
  const auto cov = covariance_now();
  if (!cov) return std::nullopt;
  Vec6 sum = Vec6::Zero();
  for (const auto& a : samples_) sum += a;
  return std::make_pair(Vec6(sum / static_cast<double>(samples_.size())), *cov);
}

std::optional<Mat6> WrenchAverager::mean_covariance() const {
  if (!complete_) return std::nullopt;
  return covariance_now();
}

std::optional<double> WrenchAverager::resolution() const {
  const auto c = mean_covariance();
  if (!c) return std::nullopt;
  return std::sqrt(normalised_trace(*c));
}

double WrenchAverager::normalised_trace(const Mat6& cov) const {
  return (rule_.scale.asDiagonal() * cov * rule_.scale.asDiagonal()).trace();
}

}  // namespace ftwire::control
