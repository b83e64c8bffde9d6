#include "ftwire/rod/forward.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <optional>

#include "ftwire/rod/cvode_integrator.hpp"
#include "ftwire/rod/integrator.hpp"
#include "ftwire/rod/metric.hpp"
#include "ftwire/rod/self_intersection.hpp"
#include "ftwire/rod/stability.hpp"

namespace ftwire::rod {

namespace {

/// Singular set tolerance on the dimensionless |(â2, â3, â5, â6)|.
constexpr double kSingularTolerance = 1e-9;

/// Fixed-step Lie-group integrator (fast transposed-variational path, sixth-order
/// lie_rk6_step_fast or fourth-order lie_rk4_step_fast): advance by h; `partial` restarts from
/// a stored state.
struct LieStepper {
  using State = LieState;
  RodCoefficients rc;
  bool variational = true;
  bool sixth = true;
  static State initial(const Vec6& a) { return LieState::initial(a); }
  void step(State& s, double h, bool var) const {
    if (rc.loaded()) {
      lie_rk6_step_loaded(rc, h, s, var);
    } else if (sixth) {
      lie_rk6_step_fast(rc, h, s, var);
    } else {
      lie_rk4_step_fast(rc, h, s, var);
    }
  }
  bool advance(State& s, double h) {
    step(s, h, variational);
    return true;
  }
  State partial(const State& s0, double d) {
    State s = s0;
    step(s, d, true);
    return s;
  }
};

/// Sagitta allowance of the self-intersection polyline, as a fraction of the wire diameter.
constexpr double kSagittaFraction = 0.05;

/// CVODE: one continuous adaptive run through the output grid; partial steps (root
/// refinement) restart a fresh run from the stored state.
struct CvodeStepper {
  using State = RodState;
  static State initial(const Vec6& a) { return RodState::initial(a); }
  const WireParams* p = nullptr;
  double rtol = 1e-8;
  double atol = 1e-10;
  Vec3 load = Vec3::Zero();
  bool variational = true;
  std::unique_ptr<CvodeIntegrator> run;
  std::string error;
  void start(const RodState& s0) {
    run = std::make_unique<CvodeIntegrator>(*p, s0, variational, rtol, atol, load);
  }
  bool advance(RodState& s, double h) {
    if (!run->advance_to(s.t + h, s)) {
      error = run->error();
      return false;
    }
    return true;
  }
  RodState partial(const RodState& s0, double d) {
    CvodeIntegrator tmp(*p, s0, true, rtol, atol, load);
    RodState s = s0;
    if (!tmp.advance_to(s0.t + d, s)) s.J.setConstant(std::nan(""));
    return s;
  }
};

/// J(t) and M(t) of either stepper's state.
const Mat6& jac(const RodState& s) { return s.J; }
Mat6 jac(const LieState& s) { return s.J(); }
const Mat6& dmu(const RodState& s) { return s.M; }
Mat6 dmu(const LieState& s) { return s.M(); }

/// Determinant of a 6×6 matrix by Gaussian elimination with partial pivoting, fixed-size loops
/// (column operations on contiguous columns; ~5× fewer instructions than the generic LU).
double det6(Mat6 A) {
  double det = 1.0;
  for (int k = 0; k < 6; ++k) {
    int piv = k;
    double best = std::abs(A(k, k));
    for (int i = k + 1; i < 6; ++i) {
      if (std::abs(A(i, k)) > best) {
        best = std::abs(A(i, k));
        piv = i;
      }
    }
    if (best == 0.0) return 0.0;
    if (piv != k) {
      A.row(piv).swap(A.row(k));
      det = -det;
    }
    const double d = A(k, k);
    det *= d;
    double l[6];
    for (int i = k + 1; i < 6; ++i) l[i] = A(i, k) / d;
    for (int j = k + 1; j < 6; ++j) {
      const double akj = A(k, j);
      for (int i = k + 1; i < 6; ++i) A(i, j) -= l[i] * akj;
    }
  }
  return det;
}

/// Element-wise scale of dimensionless_jacobian(): Ĵ = J ∘ S (same as stability.cpp).
Mat6 dimensionless_scale(const WireParams& p) {
  Mat6 S = dimensionless_jacobian(p, Mat6::Ones());
  return S;
}

double det_hat(const Mat6& S, const Mat6& J) { return det6(J.cwiseProduct(S)); }

/// Hadamard ratio |det A| / Π‖A_j‖ ∈ [0, 1]: scale-free measure of how close A is to singular.
double hadamard_ratio(const Mat6& A, double det) {
  double prod = 1.0;
  for (int j = 0; j < 6; ++j) prod *= A.col(j).squaredNorm();
  return prod > 0.0 ? std::abs(det) / std::sqrt(prod) : 0.0;
}

/// Refines a sign change of det Ĵ between s_prev (det d0) and s_prev advanced by h (det d1)
/// by the Illinois variant of regula falsi on the partial step length. Returns the arc length.
template <class Stepper>
double refine_root(const WireParams& p, const Mat6& S, Stepper& st, const typename Stepper::State& s_prev,
                   double h, double d0, double d1) {
  double a = 0.0;
  double b = h;
  double fa = d0;
  double fb = d1;
  const double tol = 1e-13 * p.L;
  for (int it = 0; it < 100 && std::abs(b - a) > tol; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = det_hat(S, jac(st.partial(s_prev, c)));
    if (!std::isfinite(fc)) break;
    if (fc == 0.0) return s_prev.t + c;
    if ((fc > 0.0) != (fb > 0.0)) {
      a = b;
      fa = fb;
    } else {
      fa *= 0.5;
    }
    b = c;
    fb = fc;
  }
  return s_prev.t + b;
}

/// σ_min/σ_max of Ĵ.
double singular_ratio(const WireParams& p, const Mat6& J) {
  const Eigen::JacobiSVD<Mat6> svd(dimensionless_jacobian(p, J));
  const auto& sv = svd.singularValues();
  return sv(0) > 0.0 ? sv(5) / sv(0) : 0.0;
}

/// Hadamard-ratio dips below this fraction of its running maximum trigger the SVD cross-check.
constexpr double kDipFraction = 1e-3;

/// Golden-section minimum of f over [0, w] and f at both ends.
struct GoldenMinimum {
  double min = 0.0;
  double end_min = 0.0;
  double end_max = 0.0;
};
template <class F>
GoldenMinimum golden_minimum(const F& f, double w) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = 0.0;
  double b = w;
  const double fa = f(a);
  const double fb = f(b);
  double x1 = b - g * (b - a);
  double x2 = a + g * (b - a);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int it = 0; it < 40; ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = f(x2);
    }
  }
  return {std::min(f1, f2), std::min(fa, fb), std::max(fa, fb)};
}

/// Double-root test over [s0.t, s0.t + w] (a sign test cannot see one). A double root (det Ĵ
/// touching zero, or two roots closer than a grid step) drives σ_min/σ_max of Ĵ to ~0 while a
/// shallow dip keeps it comparable to the bracket's values. Where Ĵ is nearly singular all along
/// (close to the singular set, where σ_min stays small everywhere) the golden-section minimum of
/// |det Ĵ| itself is compared with its values at both ends instead (`det_mode`): ~0 at a double
/// root, the ends' order at a shallow dip.
template <class Stepper>
bool double_root_between(const WireParams& p, const Mat6& S, Stepper& st, const typename Stepper::State& s0,
                         double w, bool det_mode) {
  if (det_mode) {
    const GoldenMinimum m =
        golden_minimum([&](double x) { return std::abs(det_hat(S, jac(st.partial(s0, x)))); }, w);
    return m.min < kDoubleRootTolerance * m.end_min;
  }
  const GoldenMinimum m =
      golden_minimum([&](double x) { return singular_ratio(p, jac(st.partial(s0, x))); }, w);
  return m.min < kDoubleRootTolerance * m.end_max;
}

/// Centreline jet at a step node: p, p' = R e1, p'' = R (u × e1) (u the curvature there).
struct Jet {
  Vec3 p, d1, d2;
};
Jet jet(const RodCoefficients& rc, const Mat3& R, const Vec3& p, const Vec6& mu) {
  const Vec3 u = curvature(rc, mu);
  return {p, R.col(0), u(2) * R.col(1) - u(1) * R.col(2)};
}

/// Quintic Hermite interpolation of the centreline between two step nodes (value, first and
/// second derivative at both ends), at fraction s ∈ [0, 1] of a step of length h. Error
/// ≤ h⁶ max|p⁽⁶⁾| / 46080: far below the integrator's error at the default step counts.
Vec3 hermite5(const Jet& a, const Jet& b, double h, double s) {
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double s4 = s3 * s;
  const double s5 = s4 * s;
  const double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
  const double h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
  const double h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
  const double h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
  const double h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
  const double h5 = 0.5 * s3 - s4 + 0.5 * s5;
  return h0 * a.p + (h1 * h) * a.d1 + (h2 * h * h) * a.d2 + h3 * b.p + (h4 * h) * b.d1 + (h5 * h * h) * b.d2;
}

/// Integrates on `total` uniform steps. If `sub` > 0 every sub-th step ends at an output point
/// (aligned grid, intervals·sub = total); if sub = 0 the output points are interpolated
/// (hermite5) from the step nodes around them.
template <class Stepper>
void integrate(const WireParams& p, const Vec6& a, const ForwardOptions& opt, Stepper& st, int intervals,
               int total, int sub, bool variational, ForwardResult& r) {
  const double h = p.L / total;
  const bool stab = opt.stability;
  const bool want_nodes = opt.self_intersection;
  // Self-intersection polyline: the step nodes, each step split into node_sub chords (quintic
  // Hermite points) so that the chord sagitta h²κ/8 stays below kSagittaFraction of the wire
  // diameter, κ ≤ λ/L the curvature scale of the load (stability.hpp).
  const double lambda = load_scale(p, a, opt.load);
  const double kappa = (lambda + (p.u_rest * p.L).norm()) / p.L;
  const double h_node = std::sqrt(8.0 * kSagittaFraction * 2.0 * p.radius / kappa);
  const int node_sub = want_nodes ? std::clamp(static_cast<int>(std::ceil(h / h_node)), 1, 64) : 1;
  const RodCoefficients rc = RodCoefficients::from(p, opt.load);
  const Mat6 S = dimensionless_scale(p);
  using State = typename Stepper::State;
  State s = Stepper::initial(a);
  State s_prev = s;
  std::vector<Vec3> nodes;
  if (want_nodes) {
    nodes.reserve(static_cast<std::size_t>(total) * static_cast<std::size_t>(node_sub) + 1);
    nodes.push_back(s.p);
  }
  const auto m = static_cast<std::size_t>(intervals) + 1;
  r.points.reserve(m);
  r.points.push_back(s.p);
  if (opt.frames) {
    r.frames.reserve(m);
    r.frames.push_back(s.R);
  }
  if (opt.point_jacobians) {
    r.point_jacobians.reserve(m);
    r.point_jacobians.emplace_back(Eigen::Matrix<double, 3, 6>::Zero());
  }
  // Interpolated output: next output index and the jet at the previous node.
  int next_out = 1;
  const double dt_out = p.L / intervals;
  const bool want_jets = sub == 0 || node_sub > 1;
  Jet jet_prev = want_jets ? jet(rc, s.R, s.p, s.mu) : Jet{};
  const double t_skip = stability_skip(lambda) * p.L;
  bool have_ref = false;
  double d_prev = 0.0;
  double d_prev2 = 0.0;
  double det_max = 0.0;
  double ratio_prev = -1.0;
  double ratio_prev2 = -1.0;
  double ratio_max = 0.0;
  State s_before_prev = s;
  if (stab) {
    r.det_t.reserve(static_cast<std::size_t>(total) + 1);
    r.det.reserve(static_cast<std::size_t>(total) + 1);
    r.det_t.push_back(0.0);
    r.det.push_back(0.0);
  }
  for (int i = 1; i <= total; ++i) {
    if (stab) {
      s_before_prev = s_prev;
      s_prev = s;
    }
    if (!st.advance(s, h)) {
      r.ok = false;
      return;
    }
    if (i == total) s.t = p.L;  // no round-off drift at the tip
    const Jet jet_cur = want_jets ? jet(rc, s.R, s.p, s.mu) : Jet{};
    if (want_nodes) {
      for (int k = 1; k < node_sub; ++k)
        nodes.push_back(hermite5(jet_prev, jet_cur, h, double(k) / node_sub));
      nodes.push_back(s.p);
    }
    if (sub > 0) {
      if (i % sub == 0) {
        r.points.push_back(s.p);
        if (opt.frames) r.frames.push_back(s.R);
        if (opt.point_jacobians) r.point_jacobians.push_back(s.R * jac(s).template bottomRows<3>());
      }
    } else {
      const double t0 = (i - 1) * h;
      while (next_out < intervals && next_out * dt_out <= i * h) {
        const double frac = std::clamp((next_out * dt_out - t0) / h, 0.0, 1.0);
        r.points.push_back(hermite5(jet_prev, jet_cur, h, frac));
        ++next_out;
      }
      if (i == total) r.points.push_back(s.p);
    }
    jet_prev = jet_cur;
    if (!stab) continue;
    const Mat6 Jh = jac(s).cwiseProduct(S);
    const double d = det6(Jh);
    r.det_t.push_back(s.t);
    r.det.push_back(d);
    if (s.t < t_skip) continue;  // first-steps rule (stability.hpp)
    const double ratio = hadamard_ratio(Jh, d);
    if (!have_ref) {
      have_ref = true;
      // The leading t̃¹⁴ term of det Ĵ is positive: a negative first kept sample means a
      // conjugate point before t_skip (only possible if the integrator is under-resolved).
      if (!(d > 0.0)) r.conjugate_points.push_back(s.t);
    } else if ((d > 0.0) != (d_prev > 0.0) || d == 0.0) {
      r.conjugate_points.push_back(refine_root(p, S, st, s_prev, h, d_prev, d));
    } else {
      // A deep local minimum of the Hadamard ratio, or of |det Ĵ| itself (where columns of Ĵ
      // vanish with det, e.g. a symmetric column buckling in two planes at once, the ratio
      // does not dip), at s_prev: cross-check for a double root, which the sign test cannot see.
      const bool ratio_dip = ratio_prev >= 0.0 && ratio_prev2 >= 0.0 && ratio_prev < ratio_prev2 &&
                             ratio_prev <= ratio && ratio_prev < kDipFraction * ratio_max;
      const bool det_dip = ratio_prev2 >= 0.0 && std::abs(d_prev) < std::abs(d_prev2) &&
                           std::abs(d_prev) <= std::abs(d) && std::abs(d_prev) < kDipFraction * det_max;
      if ((ratio_dip && double_root_between(p, S, st, s_before_prev, 2.0 * h, false)) ||
          (det_dip && double_root_between(p, S, st, s_before_prev, 2.0 * h, true)))
        r.conjugate_points.push_back(s_prev.t);
    }
    ratio_max = std::max(ratio_max, ratio);
    det_max = std::max(det_max, std::abs(d));
    d_prev2 = d_prev;
    d_prev = d;
    ratio_prev2 = ratio_prev;
    ratio_prev = ratio;
  }
  r.tip = s.pose();
  r.tip_wrench = s.mu;
  if (variational) {
    r.jacobian = jac(s);
    r.dmu_da = dmu(s);
  }
  r.energy = s.energy;
  if (stab) {
    const Eigen::JacobiSVD<Mat6> svd(dimensionless_jacobian(p, jac(s)));
    r.min_singular = svd.singularValues()(5);
    r.stable = have_ref && r.conjugate_points.empty() && !r.singular;
  }
  if (want_nodes)
    r.self_intersecting =
        self_intersecting(nodes, h / node_sub, 2.0 * p.radius, M_PI * 2.0 * p.radius + 2.0 * h / node_sub);
  r.ok = true;
}

}  // namespace

bool is_singular(const WireParams& p, const Vec6& a) {
  const Vec6 ah = normalise(p, a);
  const double off = std::sqrt(ah(1) * ah(1) + ah(2) * ah(2) + ah(4) * ah(4) + ah(5) * ah(5));
  return off <= kSingularTolerance;
}

bool is_singular(const WireParams& p, const Vec6& a, const Vec3& load) {
  // A lateral load bends every straight configuration: only an axial load keeps the symmetry.
  const double lateral = std::hypot(load.y(), load.z()) * p.L * p.L * p.L / p.c(1);
  return is_singular(p, a) && lateral <= kSingularTolerance;
}

ForwardResult forward(const WireParams& p, const Vec6& a, const ForwardOptions& opt_in) {
  ForwardResult r;
  if (auto e = p.validate()) {
    r.error = *e;
    return r;
  }
  if (!a.allFinite()) {
    r.error = "wrench a must be finite";
    return r;
  }
  if (opt_in.points < 2) {
    r.error = "points must be >= 2";
    return r;
  }
  if (opt_in.steps < 0) {
    r.error = "steps must be >= 0";
    return r;
  }
  if (!opt_in.load.allFinite()) {
    r.error = "load must be finite";
    return r;
  }
  const bool loaded = opt_in.load != Vec3::Zero();
  if (loaded && opt_in.integrator == Integrator::kLieRk4) {
    r.error = "a distributed load needs the kLieRk6 or kCvode integrator";
    return r;
  }
  ForwardOptions opt = opt_in;
  if (opt.stability || opt.point_jacobians) opt.jacobian = true;
  r.singular = loaded ? is_singular(p, a, opt.load) : is_singular(p, a);
  const int intervals = opt.points - 1;
  // Default grids: the sixth-order rule for kLieRk6; the (denser) fourth-order rule for
  // kLieRk4 and as the output / sign-test grid of the CVODE reference.
  const bool shape_only = !opt.jacobian && !opt.frames;
  const int wanted = opt.steps > 0 ? opt.steps
                     : opt.integrator == Integrator::kLieRk6
                         ? (shape_only ? default_steps_shape(p, a, opt.load) : default_steps(p, a, opt.load))
                         : default_steps_rk4(p, a, opt.load);
  // Step grid. Frames, point Jacobians and the CVODE reference need state at the output points:
  // aligned grid (every sub-th step ends at one, at least `wanted` steps). Plain points with the
  // fixed-step integrator: exactly `wanted` steps, points interpolated (quintic Hermite).
  const bool aligned =
      opt.integrator == Integrator::kCvode || opt.frames || opt.point_jacobians || wanted % intervals == 0;
  const int sub = aligned ? std::max(1, (wanted + intervals - 1) / intervals) : 0;
  const int total = aligned ? intervals * sub : wanted;
  r.steps = total;
  if (opt.integrator == Integrator::kCvode) {
    CvodeStepper st;
    st.p = &p;
    st.rtol = opt.rtol;
    st.atol = opt.atol;
    st.load = opt.load;
    st.variational = opt.jacobian;
    st.start(RodState::initial(a));
    integrate(p, a, opt, st, intervals, total, sub, opt.jacobian, r);
    if (!r.ok) r.error = st.error.empty() ? "CVODE failed" : st.error;
  } else {
    LieStepper st{RodCoefficients::from(p, opt.load), opt.jacobian, opt.integrator == Integrator::kLieRk6};
    integrate(p, a, opt, st, intervals, total, sub, opt.jacobian, r);
  }
  return r;
}

}  // namespace ftwire::rod
