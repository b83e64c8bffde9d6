#pragma once
/// @file Calibration: wire-frame sensor wrench → model wrench a (what the Kirchhoff model of
/// the wire would need to explain the shape). A `Calibration` interface so that a learned
/// model (learning issue) plugs in beside the linear one.
///
/// Calibration file (JSON, written by save_calibration()):
///   { "format": "ftwire-calibration", "version": 1, "type": "linear",
///     "frame": "wire", "units": "N·m, N (torque first)",
///     "gain": [[6 numbers] × 6 rows], "offset": [6 numbers],
///     "residual_rms": [6 numbers], "samples": N }
/// Type "quadratic" adds "quadratic": [[21 numbers] × 6 rows] (QuadraticCalibration).
/// Other "type"s are created by loaders registered with register_calibration_loader().
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "ftwire/sensing/types.hpp"

namespace ftwire::sensing {

/// Maps a wire-frame wrench (τ, f), N·m and N, to the calibrated wire state a, same units.
class Calibration {
 public:
  virtual ~Calibration() = default;
  /// Must be cheap (called per sample) and must not throw; non-finite in → non-finite out.
  [[nodiscard]] virtual Vec6 apply(const Vec6& w_wire) const = 0;
  /// Type name as stored in the file ("linear", "learned", ...).
  [[nodiscard]] virtual std::string type() const = 0;
};

/// a = gain · w + offset.
class LinearCalibration final : public Calibration {
 public:
  LinearCalibration() = default;
  LinearCalibration(const Mat6& gain, const Vec6& offset) : gain_(gain), offset_(offset) {}

  [[nodiscard]] Vec6 apply(const Vec6& w) const override { return gain_ * w + offset_; }
  [[nodiscard]] std::string type() const override { return "linear"; }

  [[nodiscard]] const Mat6& gain() const { return gain_; }
  [[nodiscard]] const Vec6& offset() const { return offset_; }
  /// Fit quality kept in the file: residual RMS per axis (N·m ×3, N ×3) and the sample count.
  Vec6 residual_rms = Vec6::Zero();
  std::size_t samples = 0;

 private:
  Mat6 gain_ = Mat6::Identity();
  Vec6 offset_ = Vec6::Zero();
};

/// The 21 products w_i·w_j, i ≤ j, in the order (0,0), (0,1), …, (0,5), (1,1), …, (5,5).
using Monomials = Eigen::Matrix<double, 21, 1>;
Monomials quadratic_monomials(const Vec6& w);

/// a = gain·w + quadratic·m(w) + offset, m = quadratic_monomials. For gauges with a quadratic
/// non-linearity (x_i + κ_i·x_i² in the sensor frame, as the simulator's sensor and strain gauges
/// at large loads): the sensor-to-wire transform and the gripper's weight turn it into a full
/// quadratic form in the wire-frame wrench, which a linear calibration cannot absorb (measured on
/// nitinol-3mm-910: shape error 24 / 142 mm mean / max with the best linear calibration, 2.6 /
/// 11 mm when the simulator's quadratic term is switched off).
class QuadraticCalibration final : public Calibration {
 public:
  using Quadratic = Eigen::Matrix<double, 6, 21>;
  QuadraticCalibration() = default;
  QuadraticCalibration(const Mat6& gain, const Quadratic& quadratic, const Vec6& offset)
      : gain_(gain), quadratic_(quadratic), offset_(offset) {}

  [[nodiscard]] Vec6 apply(const Vec6& w) const override {
    return gain_ * w + quadratic_ * quadratic_monomials(w) + offset_;
  }
  [[nodiscard]] std::string type() const override { return "quadratic"; }

  [[nodiscard]] const Mat6& gain() const { return gain_; }
  [[nodiscard]] const Quadratic& quadratic() const { return quadratic_; }
  [[nodiscard]] const Vec6& offset() const { return offset_; }
  Vec6 residual_rms = Vec6::Zero();  ///< per axis (N·m ×3, N ×3), as LinearCalibration
  std::size_t samples = 0;

 private:
  Mat6 gain_ = Mat6::Identity();
  Quadratic quadratic_ = Quadratic::Zero();
  Vec6 offset_ = Vec6::Zero();
};

/// Writes `cal` as JSON. Returns a one-line error (naming the path) on failure.
std::optional<std::string> save_calibration(const LinearCalibration& cal, const std::string& path);
std::optional<std::string> save_calibration(const QuadraticCalibration& cal, const std::string& path);

/// Reads a calibration file. On failure returns nullptr and sets `error` to one line naming
/// the file and the offending key.
std::unique_ptr<Calibration> load_calibration(const std::string& path, std::string& error);

/// Factory for a non-linear calibration type: gets the file's path and its JSON text, returns
/// the model or nullptr with `error` set.
using CalibrationLoader = std::function<std::unique_ptr<Calibration>(
    const std::string& path, const std::string& json_text, std::string& error)>;
/// Registers (or replaces) the loader of `type` ("linear" and "quadratic" are built in and cannot
/// be replaced).
void register_calibration_loader(const std::string& type, CalibrationLoader loader);

}  // namespace ftwire::sensing
