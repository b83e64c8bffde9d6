#pragma once
/// @file Order statistics of per-sample shape errors (`ftwire estimate`'s summary).
#include <vector>

namespace ftwire::estimation {

/// Summary of a set of errors, in the values' unit (mm in `ftwire estimate`).
struct ErrorSummary {
  std::size_t count = 0;  ///< finite values summarised (non-finite ones are ignored)
  double median = 0.0;    ///< quantile 0.5
  double mean = 0.0;
  double p90 = 0.0;  ///< quantile 0.9
  double max = 0.0;
};

/// Quantile q ∈ [0, 1] of `sorted` (ascending, non-empty) by linear interpolation between order
/// statistics at position q·(n − 1) (numpy's default, so the median of an even count is the mean
/// of the two middle values).
double quantile_sorted(const std::vector<double>& sorted, double q);

/// Summary of the finite entries of `values`; all fields 0 when there is none.
ErrorSummary summarise_errors(const std::vector<double>& values);

}  // namespace ftwire::estimation
