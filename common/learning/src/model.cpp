/// The LibTorch part of ftwire::learning: networks, training, archive I/O (model.hpp). The only
/// translation unit of the project that includes LibTorch (compile time ~35 s).
#include "ftwire/learning/model.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "ftwire/estimation/error_summary.hpp"
#include "ftwire/estimation/polyline_distance.hpp"
#include "ftwire/learning/rotation_6d.hpp"
#include "gram_schmidt.hpp"
#include "marker_distance.hpp"

namespace ftwire::learning {
namespace {

constexpr const char* kFormat = "ftwire-learned-model";
constexpr int kVersion = 1;
constexpr const char* kMetaKey = "ftwire_meta";

/// First line of a LibTorch error (its what() carries a backtrace).
std::string first_line(const std::string& s) {
  const auto n = s.find('\n');
  return n == std::string::npos ? s : s.substr(0, n);
}

/// The networks of every kind in one module: the members a kind does not use stay null, so the
/// archive holds exactly the kind's parameters.
struct Net : torch::nn::Module {
  ModelKind kind;
  int m;       ///< output points
  int hidden;  ///< hidden width
  // fcnn, hybrid: 6 → H → H → H → 3m; lambda: 6 → H → H → H → 9 (position 3, rotation 6-D)
  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr}, out{nullptr};
  // dcnn, sncae decoder: 6 → H → 32·m/4 → (32, m/4) → ConvT → (16, m/2) → ConvT → (3, m)
  torch::nn::Linear d1{nullptr}, d2{nullptr};
  torch::nn::ConvTranspose1d dc1{nullptr}, dc2{nullptr};
  // sncae encoder: (3, m) → Conv → (16, m/2) → Conv → (32, m/4) → H → 6
  torch::nn::Conv1d ec1{nullptr}, ec2{nullptr};
  torch::nn::Linear e1{nullptr}, e2{nullptr};

  static constexpr int kPoseOutputs = 9;  ///< lambda: position (3) + 6-D rotation (6)
  static constexpr int kC1 = 32;
  static constexpr int kC2 = 16;

  Net(ModelKind k, int points, int width) : kind(k), m(points), hidden(width) {
    using torch::nn::Conv1dOptions;
    using torch::nn::ConvTranspose1dOptions;
    using torch::nn::Linear;
    using torch::nn::LinearOptions;
    if (k == ModelKind::kFcnn || k == ModelKind::kHybrid || k == ModelKind::kLambda) {
      l1 = register_module("l1", Linear(6, hidden));
      l2 = register_module("l2", Linear(hidden, hidden));
      l3 = register_module("l3", Linear(hidden, hidden));
      out = register_module("out", Linear(hidden, k == ModelKind::kLambda ? kPoseOutputs : 3 * m));
      if (k == ModelKind::kHybrid) zero_output();  // start from the physics shape
    } else {
      d1 = register_module("d1", Linear(6, hidden));
      d2 = register_module("d2", Linear(hidden, kC1 * (m / 4)));
      dc1 = register_module(
          "dc1", torch::nn::ConvTranspose1d(ConvTranspose1dOptions(kC1, kC2, 4).stride(2).padding(1)));
      dc2 = register_module(
          "dc2", torch::nn::ConvTranspose1d(ConvTranspose1dOptions(kC2, 3, 4).stride(2).padding(1)));
      if (k == ModelKind::kSncae) {
        ec1 = register_module("ec1", torch::nn::Conv1d(Conv1dOptions(3, kC2, 4).stride(2).padding(1)));
        ec2 = register_module("ec2", torch::nn::Conv1d(Conv1dOptions(kC2, kC1, 4).stride(2).padding(1)));
        e1 = register_module("e1", Linear(kC1 * (m / 4), hidden));
        e2 = register_module("e2", Linear(hidden, 6));
      }
    }
  }

  /// Normalised a (B, 6) → normalised output (B, 3m), point-major (x0, y0, z0, x1, …); lambda:
  /// (B, 9), the normalised position and the 6-D rotation's departure from the mean rotation's.
  torch::Tensor decode(const torch::Tensor& a) {
    if (l1) {
      auto h = torch::tanh(l1->forward(a));
      h = torch::tanh(l2->forward(h));
      h = torch::tanh(l3->forward(h));
      return out->forward(h);
    }
    auto h = torch::tanh(d1->forward(a));
    h = torch::tanh(d2->forward(h)).view({-1, kC1, m / 4});
    h = torch::tanh(dc1->forward(h));
    h = dc2->forward(h);                               // (B, 3, m)
    return h.permute({0, 2, 1}).reshape({-1, 3 * m});  // (B, 3m)
  }

  /// Normalised shape (B, 3m) → normalised a (B, 6) (sncae only).
  torch::Tensor encode(const torch::Tensor& y) {
    auto h = y.view({-1, m, 3}).permute({0, 2, 1}).contiguous();  // (B, 3, m)
    h = torch::tanh(ec1->forward(h));
    h = torch::tanh(ec2->forward(h)).reshape({-1, kC1 * (m / 4)});
    h = torch::tanh(e1->forward(h));
    return e2->forward(h);
  }

  void zero_output() {
    torch::NoGradGuard g;
    if (out) {
      out->weight.zero_();
      out->bias.zero_();
    } else {
      dc2->weight.zero_();
      dc2->bias.zero_();
    }
  }
};

bool finite_points(const std::vector<Vec3>& p) {
  return std::all_of(p.begin(), p.end(), [](const Vec3& x) { return x.allFinite(); });
}

/// Early stopping on the validation loss of every epoch: keeps a copy of the best epoch's
/// parameters and puts them back at the end (every kind trains through it).
class EarlyStopping {
 public:
  explicit EarlyStopping(int patience) : patience_(patience) {}
  /// Takes the validation loss of `epoch`; false and a one-line `error` when it is not finite.
  bool update(int epoch, double val, const torch::nn::Module& net, std::string& error) {
    if (!std::isfinite(val)) {
      error = "training diverged (validation loss not finite at epoch " + std::to_string(epoch) + ")";
      return false;
    }
    if (val < best_) {
      best_ = val;
      best_epoch_ = epoch;
      params_.clear();
      for (const auto& p : net.parameters()) params_.push_back(p.detach().clone());
    }
    return true;
  }
  /// No better epoch for `patience` epochs.
  [[nodiscard]] bool done(int epoch) const { return epoch - best_epoch_ >= patience_; }
  /// The best epoch's parameters back into `net`.
  void restore(torch::nn::Module& net) const {
    torch::NoGradGuard g;
    auto params = net.parameters();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(params_[i]);
  }
  [[nodiscard]] int best_epoch() const { return best_epoch_; }
  [[nodiscard]] double best_loss() const { return best_; }

 private:
  int patience_;
  double best_ = std::numeric_limits<double>::infinity();
  int best_epoch_ = 0;
  std::vector<torch::Tensor> params_;
};

}  // namespace

std::string kind_name(ModelKind k) {
  switch (k) {
    case ModelKind::kFcnn:
      return "fcnn";
    case ModelKind::kDcnn:
      return "dcnn";
    case ModelKind::kSncae:
      return "sncae";
    case ModelKind::kHybrid:
      return "hybrid";
    case ModelKind::kLambda:
      return "lambda";
  }
  return "?";
}

std::optional<ModelKind> parse_kind(const std::string& name) {
  for (ModelKind k :
       {ModelKind::kFcnn, ModelKind::kDcnn, ModelKind::kSncae, ModelKind::kHybrid, ModelKind::kLambda})
    if (kind_name(k) == name) return k;
  return std::nullopt;
}

std::string hash_training_set(const TrainingSet& data) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](double v) {
    unsigned char b[sizeof(double)];
    std::memcpy(b, &v, sizeof v);
    for (unsigned char c : b) {
      h ^= c;
      h *= 1099511628211ULL;
    }
  };
  for (std::size_t i = 0; i < data.a.size(); ++i) {
    for (int j = 0; j < 6; ++j) mix(data.a[i](j));
    if (i < data.shapes.size())
      for (const auto& p : data.shapes[i])
        for (int d = 0; d < 3; ++d) mix(p(d));
    if (i < data.poses.size())
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) mix(data.poses[i].matrix()(r, c));
  }
  std::ostringstream s;
  s << std::hex << h;
  return s.str();
}

struct Model::Impl {
  std::shared_ptr<Net> net;
  nlohmann::json meta;
  ModelKind kind = ModelKind::kFcnn;
  int m = 0;
  std::vector<double> a_mean, a_std;  ///< input normalisation (6), N·m and N
  /// Output mean (3m), m (zeros for the hybrid); lambda: (9) the mean position (m) and the 6-D
  /// representation of the mean rotation (dimensionless).
  std::vector<double> y_mean;
  double y_scale = 1.0;  ///< output scale, m (lambda: of the position only)

  /// Normalisation from the metadata (already validated).
  void normalisation_from_meta() {
    a_mean = meta["a_mean"].get<std::vector<double>>();
    a_std = meta["a_std"].get<std::vector<double>>();
    y_mean = meta["y_mean"].get<std::vector<double>>();
    y_scale = meta["y_scale"].get<double>();
  }
};

Model::Model(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

ModelKind Model::kind() const { return impl_->kind; }
int Model::points() const { return impl_->m; }
const nlohmann::json& Model::metadata() const { return impl_->meta; }
void Model::zero_output_layer() { impl_->net->zero_output(); }

std::unique_ptr<Model> Model::train(const TrainingSet& data, const TrainOptions& o,
                                    const nlohmann::json& meta, TrainReport& report, std::string& error) {
  if (o.kind == ModelKind::kLambda) return train_pose(data, o, meta, report, error);
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = data.a.size();
  const bool hybrid = o.kind == ModelKind::kHybrid;
  if (n < 8) {
    error = "too few training samples (" + std::to_string(n) + ", need at least 8)";
    return nullptr;
  }
  if (data.shapes.size() != n) {
    error = "training set: " + std::to_string(data.shapes.size()) + " shapes for " + std::to_string(n) +
            " inputs";
    return nullptr;
  }
  if (hybrid && data.physics.size() != n) {
    error = "hybrid: needs the physics shape of every sample (" + std::to_string(data.physics.size()) +
            " of " + std::to_string(n) + ")";
    return nullptr;
  }
  if (!data.markers.empty() && data.markers.size() != n) {
    error = "training set: markers for " + std::to_string(data.markers.size()) + " of " + std::to_string(n) +
            " samples";
    return nullptr;
  }
  const int m = static_cast<int>(data.shapes[0].size());
  if (m < 8 || m > 4096 || ((o.kind == ModelKind::kDcnn || o.kind == ModelKind::kSncae) && m % 4 != 0)) {
    error = "training set: " + std::to_string(m) + " points per shape (need 8..4096, a multiple of 4 for " +
            "dcnn and sncae)";
    return nullptr;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!data.a[i].allFinite()) {
      error = "training set: sample " + std::to_string(i) + " has a non-finite input";
      return nullptr;
    }
    if (static_cast<int>(data.shapes[i].size()) != m || !finite_points(data.shapes[i])) {
      error =
          "training set: sample " + std::to_string(i) + " has a shape of another size or non-finite points";
      return nullptr;
    }
    if (hybrid && (static_cast<int>(data.physics[i].size()) != m || !finite_points(data.physics[i]))) {
      error =
          "training set: sample " + std::to_string(i) + " has a physics shape of another size or non-finite";
      return nullptr;
    }
  }
  if (!(o.val_fraction > 0.0 && o.val_fraction <= 0.5)) {
    error = "validation fraction must be in (0, 0.5]";
    return nullptr;
  }
  if (o.epochs < 1 || o.patience < 1 || o.batch < 1 || o.hidden < 1 || o.hidden > 4096 ||
      !(o.learning_rate > 0.0) || !(o.weight_decay >= 0.0) || !(o.sncae_latent_weight >= 0.0) ||
      !(o.correction_penalty >= 0.0) || !std::isfinite(o.correction_penalty) || !(o.smoothness >= 0.0) ||
      !std::isfinite(o.smoothness) || !(o.stretch >= 0.0) || !std::isfinite(o.stretch) || o.threads < 1) {
    error =
        "bad training options (epochs, patience, batch, hidden, learning rate, weight decay, correction "
        "penalty, smoothness, stretch, threads)";
    return nullptr;
  }
  const bool marker_loss = o.loss == LossKind::kMarkers;
  std::size_t n_markers = 0;  // K, markers per sample (loss markers)
  if (marker_loss) {
    if (o.kind == ModelKind::kSncae) {
      error =
          "loss markers: not for sncae (its loss is built on the shape targets); use fcnn, dcnn or hybrid";
      return nullptr;
    }
    if (data.markers.size() != n || data.markers[0].empty()) {
      error = "loss markers: the training set has no markers";
      return nullptr;
    }
    n_markers = data.markers[0].size();
    for (std::size_t i = 0; i < n; ++i)
      if (data.markers[i].size() != n_markers) {
        error = "loss markers: sample " + std::to_string(i) + " has " +
                std::to_string(data.markers[i].size()) + " markers, sample 0 has " +
                std::to_string(n_markers);
        return nullptr;
      }
  }
  const auto n_val = static_cast<std::size_t>(std::ceil(o.val_fraction * static_cast<double>(n)));
  const std::size_t n_train = n - n_val;
  if (n_val < 1 || n_train < 4) {
    error = "training set too small for a validation block";
    return nullptr;
  }

  try {
    torch::set_num_threads(o.threads);
    torch::manual_seed(o.seed);
    auto impl = std::make_unique<Impl>();
    impl->kind = o.kind;
    impl->m = m;

    // Normalisation from the training part only.
    std::vector<double> a_mean(6, 0.0), a_std(6, 0.0), y_mean(static_cast<std::size_t>(3 * m), 0.0);
    auto target = [&](std::size_t i, int k, int d) {
      const auto ku = static_cast<std::size_t>(k);
      const double y = data.shapes[i][ku](d);
      return hybrid ? y - data.physics[i][ku](d) : y;
    };
    for (std::size_t i = 0; i < n_train; ++i)
      for (int j = 0; j < 6; ++j)
        a_mean[static_cast<std::size_t>(j)] += data.a[i](j) / static_cast<double>(n_train);
    for (std::size_t i = 0; i < n_train; ++i)
      for (int j = 0; j < 6; ++j) {
        const double d = data.a[i](j) - a_mean[static_cast<std::size_t>(j)];
        a_std[static_cast<std::size_t>(j)] += d * d / static_cast<double>(n_train);
      }
    for (double& s : a_std) s = s > 1e-24 ? std::sqrt(s) : 1.0;
    if (!hybrid)
      for (std::size_t i = 0; i < n_train; ++i)
        for (int k = 0; k < m; ++k)
          for (int d = 0; d < 3; ++d)
            y_mean[static_cast<std::size_t>(3 * k + d)] += target(i, k, d) / static_cast<double>(n_train);
    double ss = 0.0;
    for (std::size_t i = 0; i < n_train; ++i)
      for (int k = 0; k < m; ++k)
        for (int d = 0; d < 3; ++d) {
          const double r = target(i, k, d) - y_mean[static_cast<std::size_t>(3 * k + d)];
          ss += r * r;
        }
    double y_scale = std::sqrt(ss / static_cast<double>(n_train * static_cast<std::size_t>(3 * m)));
    if (!(y_scale > 1e-9)) y_scale = 1e-3;  // targets equal the mean (or the physics): any scale

    nlohmann::json j = meta.is_object() ? meta : nlohmann::json::object();
    j["format"] = kFormat;
    j["version"] = kVersion;
    j["kind"] = kind_name(o.kind);
    j["points"] = m;
    j["hidden"] = o.hidden;
    j["a_mean"] = a_mean;
    j["a_std"] = a_std;
    j["y_mean"] = y_mean;
    j["y_scale"] = y_scale;
    impl->meta = j;
    impl->normalisation_from_meta();
    impl->net = std::make_shared<Net>(o.kind, m, o.hidden);

    // Tensors: inputs (n, 6) and targets (n, 3m), normalised, float.
    std::vector<float> xa(n * 6), ya(n * static_cast<std::size_t>(3 * m));
    for (std::size_t i = 0; i < n; ++i) {
      for (int jj = 0; jj < 6; ++jj)
        xa[i * 6 + static_cast<std::size_t>(jj)] = static_cast<float>(
            (data.a[i](jj) - a_mean[static_cast<std::size_t>(jj)]) / a_std[static_cast<std::size_t>(jj)]);
      for (int k = 0; k < m; ++k)
        for (int d = 0; d < 3; ++d) {
          const auto e = static_cast<std::size_t>(3 * k + d);
          ya[i * static_cast<std::size_t>(3 * m) + e] =
              static_cast<float>((target(i, k, d) - y_mean[e]) / y_scale);
        }
    }
    const auto ni = static_cast<std::int64_t>(n);
    const torch::Tensor X = torch::from_blob(xa.data(), {ni, 6}, torch::kFloat).clone();
    const torch::Tensor Y = torch::from_blob(ya.data(), {ni, 3 * m}, torch::kFloat).clone();
    const auto nt = static_cast<std::int64_t>(n_train);
    const torch::Tensor Xt = X.slice(0, 0, nt), Yt = Y.slice(0, 0, nt);
    const torch::Tensor Xv = X.slice(0, nt), Yv = Y.slice(0, nt);

    // The output's base (physics shape, or the mean shape) normalised by y_scale: the predicted
    // polyline is base + net(a) in these units (loss markers, stretch).
    torch::Tensor B;
    if (marker_loss || o.stretch > 0.0) {
      std::vector<float> base(n * static_cast<std::size_t>(3 * m));
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < m; ++k)
          for (int d = 0; d < 3; ++d) {
            const auto e = static_cast<std::size_t>(3 * k + d);
            const double b = hybrid ? data.physics[i][static_cast<std::size_t>(k)](d) : y_mean[e];
            base[i * static_cast<std::size_t>(3 * m) + e] = static_cast<float>(b / y_scale);
          }
      B = torch::from_blob(base.data(), {ni, m, 3}, torch::kFloat).clone();
    }
    // Loss markers: the markers (normalised by y_scale) and their mask.
    torch::Tensor Bt, Bv, Mt, Mv, Wt, Wv;
    if (marker_loss) {
      const auto nk = static_cast<std::int64_t>(n_markers);
      std::vector<float> mk(n * n_markers * 3, 0.0F), mw(n * n_markers, 0.0F);
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < n_markers; ++k) {
          const Vec3& x = data.markers[i][k];
          if (!x.allFinite()) continue;
          for (int d = 0; d < 3; ++d)
            mk[(i * n_markers + k) * 3 + static_cast<std::size_t>(d)] = static_cast<float>(x(d) / y_scale);
          mw[i * n_markers + k] = 1.0F;
        }
      }
      const torch::Tensor M = torch::from_blob(mk.data(), {ni, nk, 3}, torch::kFloat).clone();
      const torch::Tensor W = torch::from_blob(mw.data(), {ni, nk}, torch::kFloat).clone();
      Bt = B.slice(0, 0, nt), Bv = B.slice(0, nt);
      Mt = M.slice(0, 0, nt), Mv = M.slice(0, nt);
      Wt = W.slice(0, 0, nt), Wv = W.slice(0, nt);
      if (!(Wt.sum(1) > 0).any().item<bool>()) {
        error = "loss markers: no training sample has a finite marker";
        return nullptr;
      }
    }
    // Per-sample squared marker distance (normalised²) of the output `y` (B, 3m).
    auto marker_sq = [&](const torch::Tensor& y, const torch::Tensor& base, const torch::Tensor& mk,
                         const torch::Tensor& mw) {
      return detail::marker_sq_distance(base + y.view({-1, m, 3}), mk, mw);
    };

    Net& net = *impl->net;
    torch::optim::Adam opt(net.parameters(),
                           torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay));
    const bool sncae = o.kind == ModelKind::kSncae;
    const double w = o.sncae_latent_weight;
    const double penalty = o.correction_penalty;
    const double smooth = o.smoothness * std::pow(static_cast<double>(m - 1), 4);
    // Stretch: the reference segment length ℓ (normalised), the mean over the training targets.
    double seg = 0.0;
    for (std::size_t i = 0; i < n_train; ++i)
      for (int k = 0; k + 1 < m; ++k)
        seg += (data.shapes[i][static_cast<std::size_t>(k + 1)] - data.shapes[i][static_cast<std::size_t>(k)])
                   .norm() /
               static_cast<double>(n_train * static_cast<std::size_t>(m - 1));
    seg /= y_scale;
    auto loss_of = [&](const torch::Tensor& idx) {
      const torch::Tensor x = Xt.index_select(0, idx);
      const torch::Tensor out = net.decode(x);
      torch::Tensor loss;
      if (marker_loss) {
        loss =
            marker_sq(out, Bt.index_select(0, idx), Mt.index_select(0, idx), Wt.index_select(0, idx)).mean();
      } else {
        const torch::Tensor y = Yt.index_select(0, idx);
        loss = torch::mse_loss(out, y);
        if (sncae) {
          const torch::Tensor z = net.encode(y);
          loss = loss + torch::mse_loss(net.decode(z), y) + w * torch::mse_loss(z, x);
        }
      }
      if (penalty > 0.0) loss = loss + penalty * out.pow(2).mean();
      if (smooth > 0.0) {
        const torch::Tensor c = out.view({-1, m, 3});
        const torch::Tensor dd = c.slice(1, 2, m) - 2 * c.slice(1, 1, m - 1) + c.slice(1, 0, m - 2);
        loss = loss + smooth * dd.pow(2).sum(-1).mean();
      }
      if (o.stretch > 0.0) {
        const torch::Tensor p = B.index_select(0, idx) + out.view({-1, m, 3});
        const torch::Tensor len = (p.slice(1, 1, m) - p.slice(1, 0, m - 1)).pow(2).sum(-1).add(1e-12).sqrt();
        loss = loss + o.stretch * (len / seg - 1.0).pow(2).mean();
      }
      return loss;
    };
    // Early-stopping metric of the validation block: points, the normalised squared point error;
    // markers, the median over the samples with a marker of their marker RMS (mm).
    auto validation = [&]() {
      torch::NoGradGuard g;
      const torch::Tensor out = net.decode(Xv);
      if (!marker_loss) return torch::mse_loss(out, Yv).item<double>();  // the shape error only
      const torch::Tensor d2 = marker_sq(out, Bv, Mv, Wv).contiguous();
      const torch::Tensor count = Wv.sum(1).contiguous();
      const auto d2a = d2.accessor<float, 1>();
      const auto ca = count.accessor<float, 1>();
      std::vector<double> rms;
      for (std::int64_t i = 0; i < d2.size(0); ++i)
        if (ca[i] > 0.0F) rms.push_back(1e3 * y_scale * std::sqrt(static_cast<double>(d2a[i])));
      if (rms.empty()) return 0.0;  // no validation marker: every epoch ties, the first is kept
      return estimation::summarise_errors(rms).median;
    };

    std::mt19937_64 rng(o.seed);
    std::vector<std::int64_t> perm(n_train);
    for (std::size_t i = 0; i < n_train; ++i) perm[i] = static_cast<std::int64_t>(i);
    EarlyStopping stopping(o.patience);
    int epoch = 0;
    for (epoch = 1; epoch <= o.epochs; ++epoch) {
      for (std::size_t i = n_train - 1; i > 0; --i)
        std::swap(perm[i], perm[rng() % (i + 1)]);  // Fisher–Yates
      const torch::Tensor order = torch::from_blob(perm.data(), {nt}, torch::kLong);
      double train_sum = 0.0;
      std::int64_t batches = 0;
      for (std::int64_t s = 0; s < nt; s += o.batch) {
        const torch::Tensor idx = order.slice(0, s, std::min<std::int64_t>(s + o.batch, nt));
        opt.zero_grad();
        const torch::Tensor loss = loss_of(idx);
        loss.backward();
        opt.step();
        train_sum += loss.item<double>();
        ++batches;
      }
      const double val = validation();
      if (!stopping.update(epoch, val, net, error)) return nullptr;
      if (o.progress) o.progress(epoch, o.epochs, train_sum / static_cast<double>(batches), val);
      if (stopping.done(epoch)) break;
    }
    stopping.restore(net);
    auto model = std::unique_ptr<Model>(new Model(std::move(impl)));

    // Validation error of the kept weights in mm, the metric of `ftwire estimate` when markers exist.
    std::vector<double> errs;
    std::vector<Vec3> pts;
    for (std::size_t i = n_train; i < n; ++i) {
      std::string e;
      if (!model->predict(data.a[i], hybrid ? &data.physics[i] : nullptr, pts, e)) continue;
      if (!data.markers.empty()) {
        const auto me = estimation::marker_error(pts, data.markers[i]);
        if (me.ok) errs.push_back(1e3 * me.rms_m);
      } else {
        double s2 = 0.0;
        for (int k = 0; k < m; ++k)
          s2 +=
              (pts[static_cast<std::size_t>(k)] - data.shapes[i][static_cast<std::size_t>(k)]).squaredNorm();
        errs.push_back(1e3 * std::sqrt(s2 / m));
      }
    }
    const auto summary = estimation::summarise_errors(errs);
    report.epochs = std::min(epoch, o.epochs);
    report.best_epoch = stopping.best_epoch();
    report.train_samples = n_train;
    report.val_samples = n_val;
    report.val_median_mm = summary.median;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto& mj = model->impl_->meta;
    mj["training"] = {{"seed", o.seed},
                      {"epochs", report.epochs},
                      {"best_epoch", stopping.best_epoch()},
                      {"train_samples", n_train},
                      {"val_samples", n_val},
                      {"val_fraction", o.val_fraction},
                      {"val_median_mm", report.val_median_mm},
                      {"val_loss", stopping.best_loss()},
                      {"batch", o.batch},
                      {"learning_rate", o.learning_rate},
                      {"weight_decay", o.weight_decay},
                      {"sncae_latent_weight", w},
                      {"loss", loss_name(o.loss)},
                      {"val_metric", marker_loss ? "median marker RMS (mm)" : "point MSE (normalised)"},
                      {"correction_penalty", penalty},
                      {"smoothness", o.smoothness},
                      {"stretch", o.stretch},
                      {"data_hash", hash_training_set(data)}};
    return model;
  } catch (const c10::Error& e) {
    error = "LibTorch: " + first_line(e.what_without_backtrace());
  } catch (const std::exception& e) {
    error = first_line(e.what());
  }
  return nullptr;
}

std::optional<std::string> Model::save(const std::string& path) const {
  try {
    torch::serialize::OutputArchive ar;
    impl_->net->save(ar);
    ar.write(kMetaKey, c10::IValue(impl_->meta.dump()));
    ar.save_to(path);
  } catch (const c10::Error& e) {
    return "'" + path + "': cannot write the model (" + first_line(e.what_without_backtrace()) + ")";
  } catch (const std::exception& e) {
    return "'" + path + "': cannot write the model (" + first_line(e.what()) + ")";
  }
  return std::nullopt;
}

std::unique_ptr<Model> Model::load(const std::string& path, std::string& error,
                                   std::optional<ModelKind> expected) {
  const std::string where = "model '" + path + "': ";
  if (!std::ifstream(path)) {
    error = where + "cannot read the file";
    return nullptr;
  }
  try {
    torch::serialize::InputArchive ar;
    try {
      ar.load_from(path);
    } catch (const c10::Error&) {
      error = where + "not a LibTorch archive (not a model file of `ftwire learn train`)";
      return nullptr;
    }
    c10::IValue v;
    if (!ar.try_read(kMetaKey, v) || !v.isString()) {
      error = where + "no ftwire metadata (a LibTorch archive, but not of `ftwire learn train`)";
      return nullptr;
    }
    auto impl = std::make_unique<Impl>();
    try {
      impl->meta = nlohmann::json::parse(v.toStringRef());
    } catch (const nlohmann::json::exception&) {
      error = where + "metadata is not valid JSON";
      return nullptr;
    }
    const auto& j = impl->meta;
    if (!j.is_object() || j.value("format", "") != kFormat) {
      error = where + "metadata format is not '" + std::string(kFormat) + "'";
      return nullptr;
    }
    if (j.value("version", 0) != kVersion) {
      error = where + "metadata version " + j.value("version", nlohmann::json(nullptr)).dump() +
              " (expected " + std::to_string(kVersion) + ")";
      return nullptr;
    }
    const auto kind = parse_kind(j.value("kind", ""));
    if (!kind) {
      error = where + "unknown model kind " + j.value("kind", nlohmann::json(nullptr)).dump();
      return nullptr;
    }
    if (expected && *kind != *expected) {
      error = where + "is a " + kind_name(*kind) + " model, expected " + kind_name(*expected);
      return nullptr;
    }
    auto number_array = [&j](const char* key, std::size_t size) {
      if (!j.contains(key) || !j[key].is_array() || j[key].size() != size) return false;
      return std::all_of(j[key].begin(), j[key].end(), [](const nlohmann::json& x) {
        return x.is_number() && std::isfinite(x.get<double>());
      });
    };
    const int m = j.value("points", 0);
    const int hidden = j.value("hidden", 0);
    const bool conv = *kind == ModelKind::kDcnn || *kind == ModelKind::kSncae;
    const bool lambda = *kind == ModelKind::kLambda;
    const bool points_ok = lambda ? m == 0 : m >= 8 && m <= 4096 && (!conv || m % 4 == 0);
    const std::size_t outputs = lambda ? Net::kPoseOutputs : static_cast<std::size_t>(3 * m);
    if (!points_ok || hidden < 1 || hidden > 4096 || !number_array("a_mean", 6) ||
        !number_array("a_std", 6) || !number_array("y_mean", outputs) || !j.contains("y_scale") ||
        !j["y_scale"].is_number() || !(j["y_scale"].get<double>() > 0.0)) {
      error = where + "metadata: bad points, hidden or normalisation";
      return nullptr;
    }
    impl->kind = *kind;
    impl->m = m;
    impl->normalisation_from_meta();
    impl->net = std::make_shared<Net>(*kind, m, hidden);
    try {
      impl->net->load(ar);
    } catch (const c10::Error& e) {
      error = where + "weights do not fit the metadata (" + first_line(e.what_without_backtrace()) + ")";
      return nullptr;
    }
    impl->net->eval();
    return std::unique_ptr<Model>(new Model(std::move(impl)));
  } catch (const c10::Error& e) {
    error = where + first_line(e.what_without_backtrace());
  } catch (const std::exception& e) {
    error = where + first_line(e.what());
  }
  return nullptr;
}

bool Model::predict(const Vec6& a, const std::vector<Vec3>* physics, std::vector<Vec3>& out,
                    std::string& error) const {
  const Impl& im = *impl_;
  if (!a.allFinite()) {
    error = "input wrench is not finite";
    return false;
  }
  if (im.kind == ModelKind::kLambda) {
    error = "a lambda model predicts the gripper pose, not a shape (Model::pose)";
    return false;
  }
  const bool hybrid = im.kind == ModelKind::kHybrid;
  if (hybrid &&
      (physics == nullptr || static_cast<int>(physics->size()) != im.m || !finite_points(*physics))) {
    error = "hybrid: needs a finite physics shape of " + std::to_string(im.m) + " points";
    return false;
  }
  try {
    torch::NoGradGuard g;
    float x[6];
    for (int j = 0; j < 6; ++j)
      x[j] = static_cast<float>((a(j) - im.a_mean[static_cast<std::size_t>(j)]) /
                                im.a_std[static_cast<std::size_t>(j)]);
    const torch::Tensor y = im.net->decode(torch::from_blob(x, {1, 6}, torch::kFloat)).contiguous();
    const float* yp = y.data_ptr<float>();
    out.resize(static_cast<std::size_t>(im.m));
    for (int k = 0; k < im.m; ++k) {
      Vec3 p;
      for (int d = 0; d < 3; ++d) {
        const auto e = static_cast<std::size_t>(3 * k + d);
        const double base = hybrid ? (*physics)[static_cast<std::size_t>(k)](d) : im.y_mean[e];
        p(d) = base + im.y_scale * static_cast<double>(yp[e]);
      }
      out[static_cast<std::size_t>(k)] = p;
    }
  } catch (const c10::Error& e) {
    error = "LibTorch: " + first_line(e.what_without_backtrace());
    return false;
  }
  if (!finite_points(out)) {
    error = "model output is not finite";
    return false;
  }
  return true;
}

bool Model::encode(const std::vector<Vec3>& shape, Vec6& a, std::string& error) const {
  const Impl& im = *impl_;
  if (im.kind != ModelKind::kSncae) {
    error = "only an sncae model has an encoder (this one is " + kind_name(im.kind) + ")";
    return false;
  }
  if (static_cast<int>(shape.size()) != im.m || !finite_points(shape)) {
    error = "encoder: needs " + std::to_string(im.m) + " finite points";
    return false;
  }
  try {
    torch::NoGradGuard g;
    std::vector<float> y(static_cast<std::size_t>(3 * im.m));
    for (int k = 0; k < im.m; ++k)
      for (int d = 0; d < 3; ++d) {
        const auto e = static_cast<std::size_t>(3 * k + d);
        y[e] = static_cast<float>((shape[static_cast<std::size_t>(k)](d) - im.y_mean[e]) / im.y_scale);
      }
    const torch::Tensor z =
        im.net->encode(torch::from_blob(y.data(), {1, 3 * im.m}, torch::kFloat)).contiguous();
    const float* zp = z.data_ptr<float>();
    for (int j = 0; j < 6; ++j)
      a(j) = im.a_mean[static_cast<std::size_t>(j)] +
             im.a_std[static_cast<std::size_t>(j)] * static_cast<double>(zp[j]);
  } catch (const c10::Error& e) {
    error = "LibTorch: " + first_line(e.what_without_backtrace());
    return false;
  }
  return true;
}

std::unique_ptr<Model> Model::train_pose(const TrainingSet& data, const TrainOptions& o,
                                         const nlohmann::json& meta, TrainReport& report,
                                         std::string& error) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = data.a.size();
  if (n < 8) {
    error = "too few training samples (" + std::to_string(n) + ", need at least 8)";
    return nullptr;
  }
  if (data.poses.size() != n) {
    error = "lambda: needs the gripper pose b of every sample (" + std::to_string(data.poses.size()) +
            " of " + std::to_string(n) + ")";
    return nullptr;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!data.a[i].allFinite()) {
      error = "training set: sample " + std::to_string(i) + " has a non-finite input";
      return nullptr;
    }
    const geometry::Mat3 r = data.poses[i].linear();
    if (!data.poses[i].matrix().allFinite() ||
        (r.transpose() * r - geometry::Mat3::Identity()).norm() > 1e-6 || r.determinant() < 0.0) {
      error = "training set: sample " + std::to_string(i) +
              " has a non-finite pose or one that is not a rotation";
      return nullptr;
    }
  }
  if (!(o.val_fraction > 0.0 && o.val_fraction <= 0.5)) {
    error = "validation fraction must be in (0, 0.5]";
    return nullptr;
  }
  if (o.epochs < 1 || o.patience < 1 || o.batch < 1 || o.hidden < 1 || o.hidden > 4096 ||
      !(o.learning_rate > 0.0) || !(o.weight_decay >= 0.0) || !(o.rotation_weight >= 0.0) ||
      !std::isfinite(o.rotation_weight) || o.threads < 1) {
    error =
        "bad training options (epochs, patience, batch, hidden, learning rate, weight decay, rotation "
        "weight, threads)";
    return nullptr;
  }
  if (o.loss != LossKind::kPoints || o.correction_penalty != 0.0 || o.smoothness != 0.0 || o.stretch != 0.0) {
    error = "lambda: the loss is the pose's (no markers loss, correction penalty, smoothness or stretch)";
    return nullptr;
  }
  const auto n_val = static_cast<std::size_t>(std::ceil(o.val_fraction * static_cast<double>(n)));
  const std::size_t n_train = n - n_val;
  if (n_val < 1 || n_train < 4) {
    error = "training set too small for a validation block";
    return nullptr;
  }
  try {
    torch::set_num_threads(o.threads);
    torch::manual_seed(o.seed);
    auto impl = std::make_unique<Impl>();
    impl->kind = ModelKind::kLambda;
    impl->m = 0;

    // Normalisation from the training part only: a per component; the position by its mean and
    // one RMS scale; the rotation relative to the mean rotation (Gram–Schmidt of the mean of the
    // first two columns; the identity if that is degenerate).
    const double nt_d = static_cast<double>(n_train);
    Vec6 a_mean = Vec6::Zero(), a_var = Vec6::Zero(), six_mean = Vec6::Zero();
    Vec3 p_mean = Vec3::Zero();
    for (std::size_t i = 0; i < n_train; ++i) {
      a_mean += data.a[i] / nt_d;
      p_mean += data.poses[i].translation() / nt_d;
      six_mean += rotation_to_6d(data.poses[i].linear()) / nt_d;
    }
    double ss = 0.0;
    for (std::size_t i = 0; i < n_train; ++i) {
      a_var += (data.a[i] - a_mean).cwiseAbs2() / nt_d;
      ss += (data.poses[i].translation() - p_mean).squaredNorm();
    }
    double y_scale = std::sqrt(ss / (3.0 * nt_d));
    if (!(y_scale > 1e-9)) y_scale = 1e-3;  // every position the same: any scale
    const auto r_mean = rotation_from_6d(six_mean.head<3>(), six_mean.tail<3>());
    const Vec6 six0 = rotation_to_6d(r_mean ? *r_mean : geometry::Mat3::Identity());
    std::vector<double> a_m(6), a_s(6), y_mean(Net::kPoseOutputs);
    for (int j = 0; j < 6; ++j) {
      a_m[static_cast<std::size_t>(j)] = a_mean(j);
      a_s[static_cast<std::size_t>(j)] = a_var(j) > 1e-24 ? std::sqrt(a_var(j)) : 1.0;
      y_mean[static_cast<std::size_t>(3 + j)] = six0(j);
    }
    for (int d = 0; d < 3; ++d) y_mean[static_cast<std::size_t>(d)] = p_mean(d);

    nlohmann::json j = meta.is_object() ? meta : nlohmann::json::object();
    j["format"] = kFormat;
    j["version"] = kVersion;
    j["kind"] = kind_name(ModelKind::kLambda);
    j["points"] = 0;
    j["hidden"] = o.hidden;
    j["outputs"] =
        "pose b: position (3, (b - y_mean[0:3]) / y_scale) + 6-D rotation (6, y_mean[3:9] + output, "
        "Gram-Schmidt)";
    j["a_mean"] = a_m;
    j["a_std"] = a_s;
    j["y_mean"] = y_mean;
    j["y_scale"] = y_scale;
    impl->meta = j;
    impl->normalisation_from_meta();
    impl->net = std::make_shared<Net>(ModelKind::kLambda, 0, o.hidden);

    // Tensors: inputs (n, 6) and normalised positions (n, 3), rotations (n, 3, 3), float.
    std::vector<float> xa(n * 6), pa(n * 3), ra(n * 9);
    for (std::size_t i = 0; i < n; ++i) {
      for (int jj = 0; jj < 6; ++jj)
        xa[i * 6 + static_cast<std::size_t>(jj)] = static_cast<float>(
            (data.a[i](jj) - a_m[static_cast<std::size_t>(jj)]) / a_s[static_cast<std::size_t>(jj)]);
      for (int d = 0; d < 3; ++d)
        pa[i * 3 + static_cast<std::size_t>(d)] =
            static_cast<float>((data.poses[i].translation()(d) - p_mean(d)) / y_scale);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          ra[i * 9 + static_cast<std::size_t>(3 * r + c)] = static_cast<float>(data.poses[i].linear()(r, c));
    }
    const auto ni = static_cast<std::int64_t>(n);
    const auto nt = static_cast<std::int64_t>(n_train);
    const torch::Tensor X = torch::from_blob(xa.data(), {ni, 6}, torch::kFloat).clone();
    const torch::Tensor P = torch::from_blob(pa.data(), {ni, 3}, torch::kFloat).clone();
    const torch::Tensor R = torch::from_blob(ra.data(), {ni, 3, 3}, torch::kFloat).clone();
    std::vector<float> s0(six0.data(), six0.data() + 6);
    const torch::Tensor S0 = torch::from_blob(s0.data(), {1, 6}, torch::kFloat).clone();
    const torch::Tensor Xt = X.slice(0, 0, nt), Pt = P.slice(0, 0, nt), Rt = R.slice(0, 0, nt);
    const torch::Tensor Xv = X.slice(0, nt), Pv = P.slice(0, nt), Rv = R.slice(0, nt);

    Net& net = *impl->net;
    torch::optim::Adam opt(net.parameters(),
                           torch::optim::AdamOptions(o.learning_rate).weight_decay(o.weight_decay));
    const double w = o.rotation_weight;
    // Position MSE (normalised) + w · mean |R − R_true|²_F of the inputs `x` against (p, r).
    auto loss_of = [&](const torch::Tensor& x, const torch::Tensor& p, const torch::Tensor& r) {
      const torch::Tensor out = net.decode(x);
      const torch::Tensor rot = detail::gram_schmidt(S0 + out.slice(1, 3, 9), kGramSchmidtMinNorm);
      return torch::mse_loss(out.slice(1, 0, 3), p) + w * detail::rotation_sq_distance(rot, r).mean();
    };

    std::mt19937_64 rng(o.seed);
    std::vector<std::int64_t> perm(n_train);
    for (std::size_t i = 0; i < n_train; ++i) perm[i] = static_cast<std::int64_t>(i);
    EarlyStopping stopping(o.patience);
    int epoch = 0;
    for (epoch = 1; epoch <= o.epochs; ++epoch) {
      for (std::size_t i = n_train - 1; i > 0; --i)
        std::swap(perm[i], perm[rng() % (i + 1)]);  // Fisher–Yates
      const torch::Tensor order = torch::from_blob(perm.data(), {nt}, torch::kLong);
      double train_sum = 0.0;
      std::int64_t batches = 0;
      for (std::int64_t s = 0; s < nt; s += o.batch) {
        const torch::Tensor idx = order.slice(0, s, std::min<std::int64_t>(s + o.batch, nt));
        opt.zero_grad();
        const torch::Tensor loss =
            loss_of(Xt.index_select(0, idx), Pt.index_select(0, idx), Rt.index_select(0, idx));
        loss.backward();
        opt.step();
        train_sum += loss.item<double>();
        ++batches;
      }
      double val = 0.0;
      {
        torch::NoGradGuard g;
        val = loss_of(Xv, Pv, Rv).item<double>();
      }
      if (!stopping.update(epoch, val, net, error)) return nullptr;
      if (o.progress) o.progress(epoch, o.epochs, train_sum / static_cast<double>(batches), val);
      if (stopping.done(epoch)) break;
    }
    stopping.restore(net);
    net.eval();
    auto model = std::unique_ptr<Model>(new Model(std::move(impl)));

    // Validation error of the kept weights: position (mm) and geodesic rotation angle (degrees).
    std::vector<double> pos_mm, rot_deg;
    for (std::size_t i = n_train; i < n; ++i) {
      geometry::Pose b;
      std::string e;
      if (!model->pose(data.a[i], b, e)) continue;
      pos_mm.push_back(1e3 * (b.translation() - data.poses[i].translation()).norm());
      rot_deg.push_back(rotation_angle_deg(b.linear(), data.poses[i].linear()));
    }
    report.epochs = std::min(epoch, o.epochs);
    report.best_epoch = stopping.best_epoch();
    report.train_samples = n_train;
    report.val_samples = n_val;
    report.val_median_mm = estimation::summarise_errors(pos_mm).median;
    report.val_median_deg = estimation::summarise_errors(rot_deg).median;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    auto& mj = model->impl_->meta;
    mj["training"] = {{"seed", o.seed},
                      {"epochs", report.epochs},
                      {"best_epoch", stopping.best_epoch()},
                      {"train_samples", n_train},
                      {"val_samples", n_val},
                      {"val_fraction", o.val_fraction},
                      {"val_median_mm", report.val_median_mm},
                      {"val_median_deg", report.val_median_deg},
                      {"val_loss", stopping.best_loss()},
                      {"batch", o.batch},
                      {"learning_rate", o.learning_rate},
                      {"weight_decay", o.weight_decay},
                      {"rotation_weight", w},
                      {"loss", "pose: position MSE (normalised) + rotation_weight * |R - R_true|_F^2"},
                      {"val_metric", "pose loss (normalised)"},
                      {"data_hash", hash_training_set(data)}};
    return model;
  } catch (const c10::Error& e) {
    error = "LibTorch: " + first_line(e.what_without_backtrace());
  } catch (const std::exception& e) {
    error = first_line(e.what());
  }
  return nullptr;
}

bool Model::pose(const Vec6& a, geometry::Pose& out, std::string& error) const {
  const Impl& im = *impl_;
  if (im.kind != ModelKind::kLambda) {
    error =
        "only a lambda model gives the gripper pose (this one is " + kind_name(im.kind) + ", a shape model)";
    return false;
  }
  if (!a.allFinite()) {
    error = "input wrench is not finite";
    return false;
  }
  Vec3 p, c1, c2;
  try {
    torch::NoGradGuard g;
    float x[6];
    for (int j = 0; j < 6; ++j)
      x[j] = static_cast<float>((a(j) - im.a_mean[static_cast<std::size_t>(j)]) /
                                im.a_std[static_cast<std::size_t>(j)]);
    const torch::Tensor y = im.net->decode(torch::from_blob(x, {1, 6}, torch::kFloat)).contiguous();
    const float* yp = y.data_ptr<float>();
    for (int d = 0; d < 3; ++d) {
      const auto du = static_cast<std::size_t>(d);
      p(d) = im.y_mean[du] + im.y_scale * static_cast<double>(yp[d]);
      c1(d) = im.y_mean[3 + du] + static_cast<double>(yp[3 + d]);
      c2(d) = im.y_mean[6 + du] + static_cast<double>(yp[6 + d]);
    }
  } catch (const c10::Error& e) {
    error = "LibTorch: " + first_line(e.what_without_backtrace());
    return false;
  }
  const auto r = rotation_from_6d(c1, c2);
  if (!p.allFinite() || !r) {
    error = "model output is not finite or its 6-D rotation is degenerate";
    return false;
  }
  out = geometry::Pose::Identity();
  out.linear() = *r;
  out.translation() = p;
  return true;
}

}  // namespace ftwire::learning
