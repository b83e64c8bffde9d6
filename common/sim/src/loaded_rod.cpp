/// Gravity-loaded Kirchhoff rod: RK4 integration of state, variational equations and energy.
/// Equations and their derivation: loaded_rod.hpp.
#include "ftwire/sim/loaded_rod.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "ftwire/geometry/se3.hpp"

namespace ftwire::sim {
namespace {

using geometry::hat;

/// Integrated state at one arc length.
struct State {
  Eigen::Vector4d q{1.0, 0.0, 0.0, 0.0};  ///< unit quaternion (w, x, y, z) of R
  Vec3 p = Vec3::Zero();
  Vec6 mu = Vec6::Zero();
  Mat6 M = Mat6::Identity();
  Mat6 J = Mat6::Zero();
  double E = 0.0;
};

Mat3 rotation(const Eigen::Vector4d& qv) {
  Eigen::Quaterniond q(qv(0), qv(1), qv(2), qv(3));
  q.normalize();
  return q.toRotationMatrix();
}

struct Model {
  Vec3 k;   ///< 1/c, 1/(N·m²)
  Vec3 u0;  ///< rest curvature, 1/m
  Vec3 w;   ///< weight per length in the base frame, N/m
  bool variational = true;

  /// Derivative of every state component (same layout as State).
  State rhs(const State& s) const {
    State d;
    const Mat3 R = rotation(s.q);
    const Vec3 tau = s.mu.head<3>();
    const Vec3 f = s.mu.tail<3>();
    const Vec3 u = k.cwiseProduct(tau) + u0;
    // q' = ½ q ⊗ (0, u)
    const Eigen::Vector4d& q = s.q;
    d.q << -0.5 * (q(1) * u(0) + q(2) * u(1) + q(3) * u(2)), 0.5 * (q(0) * u(0) + q(2) * u(2) - q(3) * u(1)),
        0.5 * (q(0) * u(1) + q(3) * u(0) - q(1) * u(2)), 0.5 * (q(0) * u(2) + q(1) * u(1) - q(2) * u(0));
    d.p = R.col(0);
    const Vec3 wb = R.transpose() * w;  // weight per length in the body frame
    const Vec3 e1 = Vec3::UnitX();
    d.mu.head<3>() = tau.cross(u) - e1.cross(f);
    d.mu.tail<3>() = f.cross(u) - wb;
    d.E = 0.5 * tau.dot(k.cwiseProduct(tau)) - w.dot(s.p);
    if (!variational) {
      d.M.setZero();
      d.J.setZero();
      return d;
    }
    const Mat3 uh = hat(u);
    const Mat3 e1h = hat(e1);
    const Mat3 Kd = k.asDiagonal();
    Mat6 F;
    F.topLeftCorner<3, 3>() = -uh + hat(tau) * Kd;
    F.topRightCorner<3, 3>() = -e1h;
    F.bottomLeftCorner<3, 3>() = hat(f) * Kd;
    F.bottomRightCorner<3, 3>() = -uh;
    d.M.noalias() = F * s.M;
    // − K J: only the force rows, from the rotation rows of J.
    d.M.bottomRows<3>().noalias() -= hat(wb) * s.J.topRows<3>();
    // J' = G M + H J
    d.J.topRows<3>().noalias() = Kd * s.M.topRows<3>() - uh * s.J.topRows<3>();
    d.J.bottomRows<3>().noalias() = -e1h * s.J.topRows<3>() - uh * s.J.bottomRows<3>();
    return d;
  }

  State step(const State& s, double h) const {
    const State k1 = rhs(s);
    const State k2 = rhs(axpy(s, 0.5 * h, k1));
    const State k3 = rhs(axpy(s, 0.5 * h, k2));
    const State k4 = rhs(axpy(s, h, k3));
    State n;
    const double h6 = h / 6.0;
    n.q = s.q + h6 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
    n.q.normalize();
    n.p = s.p + h6 * (k1.p + 2.0 * k2.p + 2.0 * k3.p + k4.p);
    n.mu = s.mu + h6 * (k1.mu + 2.0 * k2.mu + 2.0 * k3.mu + k4.mu);
    n.E = s.E + h6 * (k1.E + 2.0 * k2.E + 2.0 * k3.E + k4.E);
    if (variational) {
      n.M = s.M + h6 * (k1.M + 2.0 * k2.M + 2.0 * k3.M + k4.M);
      n.J = s.J + h6 * (k1.J + 2.0 * k2.J + 2.0 * k3.J + k4.J);
    }
    return n;
  }

  State axpy(const State& s, double h, const State& d) const {
    State n;
    n.q = s.q + h * d.q;
    n.p = s.p + h * d.p;
    n.mu = s.mu + h * d.mu;
    n.E = s.E + h * d.E;
    if (variational) {
      n.M = s.M + h * d.M;
      n.J = s.J + h * d.J;
    }
    return n;
  }
};

/// t-scaled dimensionless Jacobian Ĵ(t) (see header).
Mat6 scaled_jacobian(const Mat6& J, double t, double c2) {
  Mat6 S = J;
  S.bottomRows<3>() /= t;
  S.leftCols<3>() *= c2 / t;
  S.rightCols<3>() *= c2 / (t * t);
  return S;
}

/// Hadamard ratio det(A)/Π‖a_j‖ ∈ [−1, 1].
double hadamard(const Mat6& A) {
  double norms = 1.0;
  for (int j = 0; j < 6; ++j) norms *= A.col(j).norm();
  if (!(norms > 0.0)) return 0.0;
  return A.partialPivLu().determinant() / norms;
}

double singular_ratio(const Mat6& A) {
  Eigen::JacobiSVD<Mat6> svd(A);
  const auto& s = svd.singularValues();
  return s(0) > 0.0 ? s(5) / s(0) : 0.0;
}

}  // namespace

Vec3 gravity_in_base(const Pose& base_in_world, const Vec3& gravity_world) {
  return base_in_world.linear().transpose() * gravity_world;
}

RodResult integrate_rod(const Wire& wire, const Vec3& gravity_base, const Vec6& a, const RodOptions& opt) {
  RodResult r;
  if (auto err = wire.validate()) {
    r.error = *err;
    return r;
  }
  if (!a.allFinite() || !gravity_base.allFinite()) {
    r.error = "integrate_rod: a and gravity must be finite";
    return r;
  }
  if (opt.steps < 4 || opt.points < 0 || opt.points == 1) {
    r.error = "integrate_rod: steps must be >= 4 and points 0 or >= 2";
    return r;
  }
  const bool variational = opt.jacobian || opt.stability;
  Model model{wire.c.cwiseInverse(), wire.u_rest, wire.rho_a * gravity_base, variational};

  int n = opt.steps;
  int per_point = 0;
  if (opt.points >= 2) {
    per_point = (n + opt.points - 2) / (opt.points - 1);
    n = per_point * (opt.points - 1);
  }
  const double h = wire.L / n;
  const double c2 = wire.c(1);

  State s;
  s.mu = a;
  auto emit = [&](const State& st) {
    r.points.push_back(st.p);
    if (opt.frames) r.frames.push_back(rotation(st.q));
  };
  if (per_point > 0) {
    r.points.reserve(static_cast<std::size_t>(opt.points));
    emit(s);
  }

  Stability& stab = r.stability;
  stab.t_skip = std::max(4.0 * h, 0.02 * wire.L);
  double ref_sign = 0.0;
  double prev_h = 0.0;
  double prev_prev_h = 0.0;
  bool have_prev = false;
  bool found = false;
  double max_abs = 0.0;
  int kept = 0;  // samples past t_skip
  Mat6 prev_scaled = Mat6::Zero();
  std::vector<std::pair<double, Mat6>> local_minima;
  if (opt.stability) {
    stab.det_t.reserve(static_cast<std::size_t>(n));
    stab.det.reserve(static_cast<std::size_t>(n));
  }

  for (int i = 1; i <= n; ++i) {
    const State prev = s;
    s = model.step(s, h);
    if (!s.mu.allFinite() || !s.p.allFinite()) {
      std::ostringstream os;
      os << "integrate_rod: integration diverged at t = " << i * h << " m";
      r.error = os.str();
      return r;
    }
    if (per_point > 0 && i % per_point == 0) emit(s);
    if (!opt.stability) continue;
    const double t = i * h;
    const Mat6 S = scaled_jacobian(s.J, t, c2);
    const double hd = hadamard(S);
    stab.det_t.push_back(t);
    stab.det.push_back(hd);
    if (t < stab.t_skip) continue;
    if (ref_sign == 0.0) {
      ref_sign = hd >= 0.0 ? 1.0 : -1.0;
    } else if (!found && hd * ref_sign <= 0.0) {
      // Locate the sign change within [t − h, t].
      found = true;
      State sub = prev;
      const int m = 32;
      const double hs = h / m;
      double t0 = t - h;
      double d0 = prev_h;
      stab.conjugate_t = t;
      for (int j = 1; j <= m; ++j) {
        sub = model.step(sub, hs);
        const double tj = t - h + j * hs;
        const double dj = hadamard(scaled_jacobian(sub.J, tj, c2));
        if (dj * ref_sign <= 0.0) {
          stab.conjugate_t = (dj == d0) ? tj : t0 + (tj - t0) * d0 / (d0 - dj);
          break;
        }
        t0 = tj;
        d0 = dj;
      }
    }
    // Double-root cross-check: remember interior local minima of |ĥ| (tested at the end).
    if (kept >= 2 && std::abs(prev_h) <= std::abs(hd) && std::abs(prev_h) < std::abs(prev_prev_h)) {
      local_minima.push_back({std::abs(prev_h), prev_scaled});
    }
    max_abs = std::max(max_abs, std::abs(hd));
    ++kept;
    prev_prev_h = prev_h;
    prev_h = hd;
    have_prev = true;
    prev_scaled = S;
  }
  if (opt.stability) {
    double min_sv = have_prev ? singular_ratio(prev_scaled) : 0.0;
    for (const auto& [value, scaled] : local_minima) {
      min_sv = std::min(min_sv, singular_ratio(scaled));
      if (value < opt.marginal_tolerance * max_abs) stab.marginal = true;
    }
    stab.min_singular = min_sv;
    if (found) stab.marginal = false;
    stab.stable = have_prev && !found && !stab.marginal;
  }
  r.tip = geometry::make_pose(rotation(s.q), s.p);
  r.tip_wrench = s.mu;
  if (variational) {
    r.jacobian = s.J;
    r.dmu_da = s.M;
  }
  r.energy = s.E;
  r.ok = true;
  return r;
}

}  // namespace ftwire::sim
