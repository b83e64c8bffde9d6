#include "ftwire/sensing/low_pass_filter.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ftwire::sensing {

std::optional<FilterType> filter_type_from_string(const std::string& s) {
  if (s == "none") return FilterType::kNone;
  if (s == "first_order") return FilterType::kFirstOrder;
  if (s == "butterworth2") return FilterType::kButterworth2;
  return std::nullopt;
}

std::optional<std::string> LowPassConfig::validate() const {
  if (type == FilterType::kNone) return std::nullopt;
  if (!std::isfinite(rate_hz) || rate_hz <= 0.0) return "filter.rate_hz must be > 0";
  if (!std::isfinite(cutoff_hz) || cutoff_hz <= 0.0 || cutoff_hz >= 0.49 * rate_hz)
    return "filter.cutoff_hz must be in (0, 0.49·rate_hz) = (0, " + std::to_string(0.49 * rate_hz) +
           ") (got " + std::to_string(cutoff_hz) + ")";
  return std::nullopt;
}

LowPassFilter::LowPassFilter(const LowPassConfig& config) : config_(config) {
  if (auto e = config.validate()) throw std::invalid_argument(*e);
  if (config.type == FilterType::kNone) return;
  // Bilinear transform with pre-warping: the analogue prototype's cutoff maps exactly to fc.
  const double K = std::tan(std::numbers::pi * config.cutoff_hz / config.rate_hz);
  if (config.type == FilterType::kFirstOrder) {
    // H(s) = 1 / (1 + s/ωc)
    b0 = b1 = K / (1.0 + K);
    b2 = 0.0;
    a1 = (K - 1.0) / (K + 1.0);
    a2 = 0.0;
  } else {
    // H(s) = 1 / (1 + √2 s/ωc + (s/ωc)²)
    const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * K + K * K);
    b0 = K * K * norm;
    b1 = 2.0 * b0;
    b2 = b0;
    a1 = 2.0 * (K * K - 1.0) * norm;
    a2 = (1.0 - std::numbers::sqrt2 * K + K * K) * norm;
  }
}

Vec6 LowPassFilter::apply(const Vec6& x) {
  if (config_.type == FilterType::kNone) return x;
  if (!initialised_) {
    // Steady state for a constant input x (DC gain 1): y = x.
    s1_ = (b1 + b2 - a1 - a2) * x;
    s2_ = (b2 - a2) * x;
    initialised_ = true;
  }
  const Vec6 y = b0 * x + s1_;
  s1_ = b1 * x - a1 * y + s2_;
  s2_ = b2 * x - a2 * y;
  return y;
}

std::complex<double> LowPassFilter::response(double f_hz) const {
  if (config_.type == FilterType::kNone) return 1.0;
  const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * f_hz / config_.rate_hz);
  const std::complex<double> z2 = z1 * z1;
  return (b0 + b1 * z1 + b2 * z2) / (1.0 + a1 * z1 + a2 * z2);
}

}  // namespace ftwire::sensing
