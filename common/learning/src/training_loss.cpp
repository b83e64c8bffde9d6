/// The training loss kinds and the single-shape evaluation of the marker loss (training_loss.hpp),
/// through the same LibTorch function training uses (marker_distance.hpp), in double precision.
#include "ftwire/learning/training_loss.hpp"

#include <torch/torch.h>

#include <cstdint>

#include "marker_distance.hpp"

namespace ftwire::learning {

std::string loss_name(LossKind k) { return k == LossKind::kMarkers ? "markers" : "points"; }

std::optional<std::string> parse_loss(const std::string& name, LossKind& out) {
  for (LossKind k : {LossKind::kPoints, LossKind::kMarkers})
    if (loss_name(k) == name) {
      out = k;
      return std::nullopt;
    }
  std::string shown = name;  // one line whatever the input
  for (char& c : shown)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return "unknown loss '" + shown + "' (expected: points, markers)";
}

std::optional<double> marker_loss(const std::vector<geometry::Vec3>& nodes,
                                  const std::vector<geometry::Vec3>& markers,
                                  std::vector<geometry::Vec3>* gradient, std::string& error) {
  if (nodes.size() < 2) {
    error = "marker loss: the polyline needs at least 2 nodes (" + std::to_string(nodes.size()) + ")";
    return std::nullopt;
  }
  for (const auto& p : nodes)
    if (!p.allFinite()) {
      error = "marker loss: a polyline node is not finite";
      return std::nullopt;
    }
  const auto m = static_cast<std::int64_t>(nodes.size());
  const auto k = static_cast<std::int64_t>(markers.size());
  std::vector<double> xn(static_cast<std::size_t>(3 * m)), xm(static_cast<std::size_t>(3 * k), 0.0),
      w(static_cast<std::size_t>(k), 0.0);
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int d = 0; d < 3; ++d) xn[3 * i + static_cast<std::size_t>(d)] = nodes[i](d);
  bool any = false;
  for (std::size_t i = 0; i < markers.size(); ++i) {
    if (!markers[i].allFinite()) continue;
    for (int d = 0; d < 3; ++d) xm[3 * i + static_cast<std::size_t>(d)] = markers[i](d);
    w[i] = 1.0;
    any = true;
  }
  if (!any) {
    error = "marker loss: no finite marker";
    return std::nullopt;
  }
  try {
    const auto f64 = torch::TensorOptions().dtype(torch::kDouble);
    torch::Tensor tn =
        torch::from_blob(xn.data(), {1, m, 3}, f64).clone().requires_grad_(gradient != nullptr);
    const torch::Tensor tm = torch::from_blob(xm.data(), {1, k, 3}, f64).clone();
    const torch::Tensor tw = torch::from_blob(w.data(), {1, k}, f64).clone();
    const torch::Tensor loss = detail::marker_sq_distance(tn, tm, tw).sum();
    if (gradient != nullptr) {
      loss.backward();
      const torch::Tensor g = tn.grad().contiguous();
      const double* gp = g.data_ptr<double>();
      gradient->assign(nodes.size(), geometry::Vec3::Zero());
      for (std::size_t i = 0; i < nodes.size(); ++i)
        (*gradient)[i] = geometry::Vec3(gp[3 * i], gp[3 * i + 1], gp[3 * i + 2]);
    }
    return loss.item<double>();
  } catch (const c10::Error& e) {
    const std::string s = e.what_without_backtrace();
    error = "marker loss: LibTorch: " + s.substr(0, s.find('\n'));
  }
  return std::nullopt;
}

}  // namespace ftwire::learning
