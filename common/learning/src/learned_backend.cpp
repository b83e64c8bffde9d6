#include "ftwire/learning/learned_backend.hpp"

#include <cmath>

namespace ftwire::learning {

std::optional<std::string> wire_from_metadata(const nlohmann::json& meta, rod::WireParams& out) {
  if (!meta.contains("wire") || !meta["wire"].is_object()) return "metadata has no 'wire' object";
  const auto& w = meta["wire"];
  try {
    const auto c = w.at("c").get<std::vector<double>>();
    if (c.size() != 3) return "metadata 'wire.c' must have 3 entries";
    rod::WireParams p;
    p.c = Vec3(c[0], c[1], c[2]);
    p.L = w.at("L").get<double>();
    if (w.contains("radius")) p.radius = w["radius"].get<double>();
    if (auto e = p.validate()) return "metadata 'wire': " + *e;
    out = p;
  } catch (const nlohmann::json::exception&) {
    return "metadata 'wire' needs numbers c (3) and L";
  }
  return std::nullopt;
}

std::unique_ptr<estimation::ShapeBackend> physics_from_metadata(const nlohmann::json& meta,
                                                                const rod::WireParams& wire, int points,
                                                                std::string& error) {
  estimation::ShapeOptions so;
  so.points = points;
  so.stability = false;
  so.self_intersection = false;
  std::string name = "analytic";
  try {
    if (meta.contains("physics")) {
      const auto& ph = meta["physics"];
      name = ph.value("backend", "analytic");
      if (name == "loaded") {
        const auto g = ph.at("gravity_base").get<std::vector<double>>();
        if (g.size() != 3) {
          error = "metadata 'physics.gravity_base' must have 3 entries";
          return nullptr;
        }
        so.gravity_base = Vec3(g[0], g[1], g[2]);
        so.line_density_kg_m = ph.at("rho_a").get<double>();
      }
    }
  } catch (const nlohmann::json::exception&) {
    error = "metadata 'physics' needs gravity_base (3 numbers) and rho_a for the loaded backend";
    return nullptr;
  }
  return estimation::make_backend(name, wire, so, error);
}

std::unique_ptr<Model> load_with_wire(const std::string& path, std::optional<ModelKind> expected,
                                      rod::WireParams& wire, std::string& error) {
  auto model = Model::load(path, error, expected);
  if (!model) return nullptr;
  if (auto e = wire_from_metadata(model->metadata(), wire)) {
    error = "model '" + path + "': " + *e;
    return nullptr;
  }
  return model;
}

std::unique_ptr<LearnedBackend> LearnedBackend::load(const std::string& path,
                                                     const estimation::ShapeOptions& options,
                                                     std::string& error) {
  if (auto e = options.validate()) {
    error = *e;
    return nullptr;
  }
  std::unique_ptr<LearnedBackend> b(new LearnedBackend());
  b->options_ = options;
  b->model_ = Model::load(path, error);
  if (!b->model_) return nullptr;
  if (b->model_->kind() == ModelKind::kLambda) {  // said before a missing wire: the kind is the mistake
    error = "model '" + path + "': is a lambda model (a -> gripper pose), not a shape model";
    return nullptr;
  }
  if (auto e = wire_from_metadata(b->model_->metadata(), b->params_)) {
    error = "model '" + path + "': " + *e;
    return nullptr;
  }
  if (b->model_->kind() == ModelKind::kHybrid) {
    b->physics_ = physics_from_metadata(b->model_->metadata(), b->params_, b->model_->points(), error);
    if (!b->physics_) {
      error = "model '" + path + "': " + error;
      return nullptr;
    }
  }
  return b;
}

LearnedBackend::~LearnedBackend() = default;

std::string LearnedBackend::model() const { return "learned-" + kind_name(model_->kind()); }

std::optional<std::string> LearnedBackend::set_params(const rod::WireParams& p) {
  if (auto e = p.validate()) return e;
  if (physics_)
    if (auto e = physics_->set_params(p)) return e;
  params_ = p;
  return std::nullopt;
}

estimation::ShapeEstimate LearnedBackend::estimate(const Vec6& a) {
  estimation::ShapeEstimate s;
  if (!a.allFinite()) {
    s.error = "wire state is not finite";
    return s;
  }
  std::vector<Vec3> physics;
  if (physics_) {
    estimation::ShapeEstimate ph = physics_->estimate(a);
    if (!ph.ok) {
      s.error = "physics shape: " + ph.error;
      return s;
    }
    physics = std::move(ph.points);
  }
  std::vector<Vec3> pts;
  if (!model_->predict(a, physics_ ? &physics : nullptr, pts, s.error)) return s;
  // Resample m model points to the requested count along the same polyline.
  const auto m = static_cast<int>(pts.size());
  const int n = options_.points;
  s.points.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * (m - 1) / (n - 1);
    const int k = std::min(static_cast<int>(std::floor(u)), m - 2);
    const double f = u - k;
    const auto ku = static_cast<std::size_t>(k);
    s.points[static_cast<std::size_t>(i)] = (1.0 - f) * pts[ku] + f * pts[ku + 1];
  }
  s.tip = geometry::Pose::Identity();
  s.tip.translation() = s.points.back();
  s.ok = true;
  return s;
}

}  // namespace ftwire::learning
