#pragma once
/// @file Low-pass filter per axis: first-order or 2nd-order Butterworth, discretised by the
/// bilinear transform with pre-warping, so the gain is exactly 1 at DC and exactly 1/√2
/// (−3 dB) at the cutoff frequency.
///
/// The state is initialised with the first sample (no start-up transient from zero).
#include <complex>
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

enum class FilterType { kNone, kFirstOrder, kButterworth2 };

struct LowPassConfig {
  FilterType type = FilterType::kNone;
  double cutoff_hz = 20.0;  ///< −3 dB frequency, Hz; 0 < cutoff < 0.49 · rate
  double rate_hz = 100.0;   ///< nominal sample rate, Hz
  [[nodiscard]] std::optional<std::string> validate() const;
};

/// "none", "first_order", "butterworth2"; nothing for an unknown name.
std::optional<FilterType> filter_type_from_string(const std::string& s);

class LowPassFilter {
 public:
  explicit LowPassFilter(const LowPassConfig& config = {});  ///< throws std::invalid_argument

  /// Filters one sample (all six axes). Inputs must be finite (the pipeline does not feed
  /// flagged samples through the filter).
  Vec6 apply(const Vec6& x);
  /// Forgets the state: the next sample re-initialises it.
  void reset() { initialised_ = false; }
  /// Frequency response H(e^{j2πf/fs}) of the discrete filter at f (Hz).
  [[nodiscard]] std::complex<double> response(double f_hz) const;

  /// Biquad coefficients y = b0 x + b1 x₋₁ + b2 x₋₂ − a1 y₋₁ − a2 y₋₂ (a0 = 1).
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;

 private:
  LowPassConfig config_;
  bool initialised_ = false;
  Vec6 s1_ = Vec6::Zero(), s2_ = Vec6::Zero();  ///< transposed direct-form II state
};

}  // namespace ftwire::sensing
