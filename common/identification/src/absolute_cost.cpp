#include "ftwire/identification/absolute_cost.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/identification/model.hpp"

namespace ftwire::identification {
namespace {

/// Huber loss by residual scaling: each 6-block r_i with ‖r_i‖ = q > δ is scaled so that its
/// squared norm is 2δq − δ² (continuous with q² and its slope at q = δ).
void huber_in_place(Eigen::VectorXd& r, double delta) {
  for (Eigen::Index i = 0; i + 6 <= r.size(); i += 6) {
    const double q = r.segment<6>(i).norm();
    if (q > delta) r.segment<6>(i) *= std::sqrt(2.0 * delta * q - delta * delta) / q;
  }
}

}  // namespace

bool absolute_residuals(const rod::WireParams& p, std::span<const Sample> samples, const CostOptions& opt,
                        Eigen::VectorXd& r) {
  const int n = static_cast<int>(samples.size());
  r.resize(residual_count(CostKind::kAbsolute, n));
  const bool offset = opt.wrench_offset != WrenchOffset::kNone && n > 0;
  const bool whiten = opt.noise.enabled;
  const bool need_j = offset || whiten;
  const int cols = opt.wrench_offset == WrenchOffset::kLinear ? 12 : 6;
  Eigen::MatrixXd A;
  double t_mean = 0.0;
  double t_span = 1.0;
  if (offset) {
    A.resize(6 * n, cols);
    double t_min = samples[0].t;
    double t_max = samples[0].t;
    for (const Sample& s : samples) {
      t_mean += s.t / n;
      t_min = std::min(t_min, s.t);
      t_max = std::max(t_max, s.t);
    }
    t_span = std::max(t_max - t_min, 1e-9);
  }
  ModelPoint m;
  const double inv_l = 1.0 / opt.length_scale_m;
  for (int i = 0; i < n; ++i) {
    const Sample& s = samples[static_cast<std::size_t>(i)];
    if (!evaluate_model(p, opt, s.a, need_j, s.gravity_base, m)) return false;
    // Body twist from the predicted to the measured second-gripper pose (rad, m).
    Vec6 e = geometry::log_se3(m.tip.inverse() * s.b);
    e.tail<3>() *= inv_l;
    Mat6 J = m.jacobian;
    J.bottomRows<3>() *= inv_l;
    if (whiten) {
      Vec6 sa;
      sa << Vec3::Constant(opt.noise.torque_Nm), Vec3::Constant(opt.noise.force_N);
      Vec6 sb;
      sb << Vec3::Constant(opt.noise.rotation_rad), Vec3::Constant(opt.noise.translation_m * inv_l);
      Mat6 C = J * sa.cwiseAbs2().asDiagonal() * J.transpose();
      C.diagonal() += sb.cwiseAbs2();
      const Eigen::LLT<Mat6> llt(C);
      if (llt.info() != Eigen::Success) return false;
      e = llt.matrixL().solve(e);
      J = llt.matrixL().solve(J);
    }
    r.segment<6>(6 * i) = e;
    if (offset) {
      A.block<6, 6>(6 * i, 0) = J;
      if (cols == 12) A.block<6, 6>(6 * i, 6) = J * ((s.t - t_mean) / t_span);
    }
  }
  if (whiten && opt.noise.huber_delta > 0.0) huber_in_place(r, opt.noise.huber_delta);
  if (offset) {
    // r ← r + A·o*, o* = argmin ‖r + A o‖ (columns scaled to unit norm, tiny ridge so that a
    // rank-deficient A — too few or too similar samples — still gives a smooth projection).
    Eigen::VectorXd scale = A.colwise().norm().transpose();
    for (int k = 0; k < cols; ++k) scale[k] = scale[k] > 0.0 ? 1.0 / scale[k] : 0.0;
    const Eigen::MatrixXd As = A * scale.asDiagonal();
    Eigen::MatrixXd N = As.transpose() * As;
    N.diagonal().array() += 1e-10;
    const Eigen::VectorXd y = N.ldlt().solve(-(As.transpose() * r));
    r += As * y;
    if (!r.allFinite()) return false;
  }
  return true;
}

}  // namespace ftwire::identification
