#pragma once
/// @file Learned shape models (LibTorch, CPU) behind an opaque interface: this header and every
/// other public header of ftwire::learning are free of LibTorch, so only src/model.cpp pays
/// LibTorch's compile time.
///
/// Kinds (thesis chapter 5, issue #15):
/// - fcnn: a (6, normalised) → m × 3 points through a fully connected network;
/// - dcnn: a → points through 1-D transposed convolutions;
/// - sncae: supervised convolutional autoencoder; decoder a → points, encoder points → a; loss
///   |dec(enc(x)) − x|² + |dec(a) − x|² + w·|enc(x) − a|² (all normalised);
/// - hybrid: points = physics(a) + s·net(a): the network predicts only the correction of the
///   Kirchhoff shape of the same (calibrated) wrench, so the rod model carries the extrapolation;
///   the output layer starts at zero (the untrained model is the physics model exactly);
/// - lambda (Λ): a → the second gripper's pose b, not a shape: the fcnn's hidden layers with 9
///   outputs, the position (normalised like the shapes) and a 6-D rotation (c1, c2) relative to
///   the training set's mean rotation, mapped to R by Gram–Schmidt (rotation_6d.hpp). Loss: the
///   normalised position MSE + rotation_weight · mean |R − R_true|²_F (= 4(1 − cos θ) ≈ 2θ², θ
///   the geodesic angle). Evaluated by Model::pose; predict and encode refuse it, and a lambda
///   file is refused where a shape model is expected (LearnedBackend) and vice versa.
///
/// Frames and units: a = (τ1, τ2, τ3, f1, f2, f3), N·m and N, base wire frame (calibrated by the
/// calibration recorded in the metadata, or the raw sensor wrench without one); points in the
/// base wire frame, m, m of them at equal arc length t_k = k·L/(m−1); the pose b = T_base,tip
/// (translation m, rotation: tip wire frame → base wire frame).
///
/// File: one LibTorch archive holding the weights and, under the key "ftwire_meta", the JSON
/// metadata (format, kind, architecture, normalisation, wire parameters, physics backend,
/// calibration used, training-data hash, validation error). Every problem with a file (not an
/// archive, no metadata, another kind, weights that do not fit) is a one-line error.
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ftwire/geometry/types.hpp"
#include "ftwire/learning/training_loss.hpp"

namespace ftwire::learning {

using geometry::Vec3;
using geometry::Vec6;

enum class ModelKind { kFcnn, kDcnn, kSncae, kHybrid, kLambda };

/// "fcnn", "dcnn", "sncae", "hybrid", "lambda".
std::string kind_name(ModelKind k);
/// Inverse of kind_name; nothing for an unknown name.
std::optional<ModelKind> parse_kind(const std::string& name);

/// Training samples in recording order (the validation block is the contiguous tail).
struct TrainingSet {
  std::vector<Vec6> a;                    ///< model input per sample (N·m, N, base wire frame)
  std::vector<std::vector<Vec3>> shapes;  ///< target centreline per sample, m points each (m); lambda: unused
  /// lambda: the target gripper pose b per sample (second gripper's wire frame in the base wire
  /// frame; translation m, rotation orthonormal); the other kinds: unused.
  std::vector<geometry::Pose> poses;
  std::vector<std::vector<Vec3>> physics;  ///< hybrid: physics shape of a, m points (m); else empty
  /// Optional markers per sample (m, NaN = missing): the validation error is then the marker
  /// RMS of `ftwire estimate` (estimation::marker_error); without them, the RMS point error.
  /// Required by LossKind::kMarkers (the same count for every sample).
  std::vector<std::vector<Vec3>> markers;
};

struct TrainOptions {
  ModelKind kind = ModelKind::kFcnn;
  std::uint64_t seed = 0;            ///< torch::manual_seed and the mini-batch order
  int epochs = 800;                  ///< maximum number of epochs
  int patience = 80;                 ///< early stopping: epochs without a better validation loss
  double val_fraction = 0.15;        ///< contiguous validation block at the end, in (0, 0.5]
  int batch = 32;                    ///< mini-batch size
  double learning_rate = 1e-3;       ///< Adam
  double weight_decay = 1e-5;        ///< Adam (L2)
  int hidden = 128;                  ///< width of the hidden layers
  double sncae_latent_weight = 1.0;  ///< w of the SnCAE loss
  int threads = 1;                   ///< torch::set_num_threads (1: deterministic)
  /// lambda: weight of the rotation term mean |R − R_true|²_F (dimensionless) against the
  /// normalised position MSE. At 1, 1° of rotation error (≈ 6.1e-4) weighs as much as a position
  /// error of ≈ 2.5 % of the positions' standard deviation per coordinate.
  double rotation_weight = 1.0;
  /// Training loss and early-stopping metric (training_loss.hpp). kMarkers: fcnn, dcnn, hybrid
  /// (not sncae, whose loss is built on the shape targets); needs TrainingSet::markers.
  LossKind loss = LossKind::kPoints;
  /// λ ≥ 0: adds λ · mean(net(a)²) (normalised output) to the loss. For the hybrid this pulls
  /// the correction towards zero, i.e. towards the physics shape; for the other kinds towards
  /// the mean training shape. 0: no term.
  double correction_penalty = 0.0;
  /// μ ≥ 0: adds μ · (m−1)⁴ · mean_k |c_{k+1} − 2c_k + c_{k−1}|² of the network output c (normalised;
  /// for the hybrid the correction, else the departure from the mean shape): a discretised
  /// ∫|c''|² over the unit arc length. It keeps the correction a smooth curve: the marker loss
  /// alone (closest point, no ordering) is also minimised by a polyline that zig-zags through the
  /// markers (measured: 4 m long, 175° turns per segment). 0: no term.
  double smoothness = 0.0;
  /// ν ≥ 0: adds ν · mean_k (|p_{k+1} − p_k| / ℓ − 1)² of the predicted polyline p, with ℓ the
  /// mean segment length of the training targets (≈ L/(m−1)): the wire is inextensible, and a
  /// polyline that games the marker loss has to be longer than the wire. 0: no term.
  double stretch = 0.0;
  /// Called once per epoch (epoch from 1); train_loss in normalised units, val_loss the
  /// early-stopping metric (points: normalised squared error; markers: median marker RMS, mm).
  /// May be empty.
  std::function<void(int epoch, int max_epochs, double train_loss, double val_loss)> progress;
};

/// Outcome of Model::train besides the model.
struct TrainReport {
  int epochs = 0;      ///< epochs run (≤ options.epochs)
  int best_epoch = 0;  ///< epoch whose weights were kept
  std::size_t train_samples = 0;
  std::size_t val_samples = 0;
  double val_median_mm = 0.0;   ///< median validation error of the kept weights, mm (lambda: position)
  double val_median_deg = 0.0;  ///< lambda: median validation rotation error (geodesic), degrees; else 0
  double seconds = 0.0;
};

/// FNV-1a 64-bit hash of the training data (inputs and targets, as doubles), hex: recorded in
/// the metadata so a model can be traced to its data.
std::string hash_training_set(const TrainingSet& data);

class Model {
 public:
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  /// Trains a model on `data` (validation: the last ⌈val_fraction·n⌉ samples). `meta` is
  /// copied into the metadata (wire parameters, physics backend, calibration; see
  /// `ftwire learn train`); kind, architecture, normalisation, data hash, samples, epochs and
  /// the validation error are added. nullptr and a one-line `error` on bad data or options
  /// (sizes that differ, non-finite values, too few samples, hybrid without physics shapes,
  /// lambda without poses). For lambda the validation error is the position error (mm) and the
  /// rotation error (degrees) of the pose.
  static std::unique_ptr<Model> train(const TrainingSet& data, const TrainOptions& options,
                                      const nlohmann::json& meta, TrainReport& report, std::string& error);

  /// Loads a model file; with `expected`, a model of another kind is refused. nullptr and a
  /// one-line `error` (naming the file) on any problem.
  static std::unique_ptr<Model> load(const std::string& path, std::string& error,
                                     std::optional<ModelKind> expected = std::nullopt);

  /// Writes the model file. A one-line error on failure.
  [[nodiscard]] std::optional<std::string> save(const std::string& path) const;

  [[nodiscard]] ModelKind kind() const;
  /// m, the number of output points (0 for lambda).
  [[nodiscard]] int points() const;
  /// The metadata as stored in the file.
  [[nodiscard]] const nlohmann::json& metadata() const;

  /// Shape for input a (m points, m). `physics` (m points) is required for the hybrid and
  /// ignored otherwise. false and a one-line `error` on non-finite input, a wrong size or a
  /// lambda model (not a shape model: use pose).
  bool predict(const Vec6& a, const std::vector<Vec3>* physics, std::vector<Vec3>& out,
               std::string& error) const;

  /// Λ: the second gripper's pose b for input a (base wire frame; translation m, a proper
  /// rotation from the Gram–Schmidt map). false and a one-line `error` for another kind,
  /// non-finite input or a degenerate network output.
  bool pose(const Vec6& a, geometry::Pose& out, std::string& error) const;

  /// SnCAE encoder: a shape (m points, m) → the wrench a whose decoded shape it is (used for
  /// goal shapes). false and a one-line error for another kind or a bad shape.
  bool encode(const std::vector<Vec3>& shape, Vec6& a, std::string& error) const;

  /// Sets the output layer's weights and bias to zero. For the hybrid this makes the output the
  /// physics shape exactly (tests).
  void zero_output_layer();

 private:
  struct Impl;
  explicit Model(std::unique_ptr<Impl> impl);
  /// train() of the lambda kind (pose targets instead of shapes).
  static std::unique_ptr<Model> train_pose(const TrainingSet& data, const TrainOptions& options,
                                           const nlohmann::json& meta, TrainReport& report,
                                           std::string& error);
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftwire::learning
