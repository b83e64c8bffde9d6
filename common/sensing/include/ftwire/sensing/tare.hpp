#pragma once
/// @file Tare: on request, the bias is the average of the next n valid samples.
///
/// In the pipeline it runs after gravity compensation, so the bias is the sensor's own offset
/// and not the gripper's weight at the orientation of the tare (which gravity compensation
/// handles at every orientation). Tare with nothing but the gripper on the sensor.
#include <cstdint>
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

struct TareConfig {
  int samples = 100;         ///< n: valid samples averaged by one tare (≥ 1)
  Vec6 bias = Vec6::Zero();  ///< initial bias (τ, f), sensor frame, N·m and N
  [[nodiscard]] std::optional<std::string> validate() const;
};

class Tare {
 public:
  explicit Tare(const TareConfig& config = {});  ///< throws std::invalid_argument on a bad config

  /// Starts (or restarts) collecting the next `samples` valid samples.
  void request();
  [[nodiscard]] bool in_progress() const { return collected_ >= 0; }

  /// Returns w − bias (sensor frame). While a tare is collecting, a sample whose `flags` has no
  /// kInvalidMask bit is accumulated; kFlagTaring is OR-ed into `flags` until the new bias is in
  /// place (the previous bias is applied meanwhile).
  Vec6 apply(const Vec6& w, std::uint32_t& flags);

  [[nodiscard]] const Vec6& bias() const { return bias_; }
  void set_bias(const Vec6& b) { bias_ = b; }

 private:
  int n_;
  Vec6 bias_;
  Vec6 sum_ = Vec6::Zero();
  int collected_ = -1;  ///< −1: idle
};

}  // namespace ftwire::sensing
