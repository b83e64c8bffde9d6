#pragma once
/// @file Outcome of an identification update: an estimate, or the reason there is none.
#include <string_view>

namespace ftwire::identification {

/// Why an update did (kOk) or did not produce an estimate. Anything but kOk means the
/// parameters in the Estimate are not to be used.
enum class Status {
  kOk,             ///< estimate available (see Estimate::converged for its quality)
  kNoUpdate,       ///< update() was never called since construction / reset
  kTooFewSamples,  ///< fewer samples than EstimatorConfig::min_samples
  kSinglePose,     ///< fewer distinct poses than required: the data do not excite the wire
  kInvalidSample,  ///< a sample had NaN/Inf or a non-rotation (batch entry points only)
  kUnobservable,   ///< the cost's curvature at the optimum is rank-deficient: some parameter
                   ///< is not determined by these data (e.g. no torsion, straight wire)
  kModelFailure,   ///< the rod model failed for every candidate parameter set
};

/// Stable lower-case name, used in JSON and logs ("ok", "too_few_samples", ...).
std::string_view to_string(Status s);
/// Inverse of to_string(); returns false if `name` is not a status name.
bool from_string(std::string_view name, Status& out);

}  // namespace ftwire::identification
