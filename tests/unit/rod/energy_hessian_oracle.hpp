#pragma once
/// @file An independent stability oracle for tests: the energy Hessian of a discretised rod.
///
/// Nothing here shares code with the model's stability test (det J sign, rod/stability.hpp):
/// the oracle discretises the rod's *energy* and asks whether the equilibrium is a strict
/// constrained minimum. Slow (dense linear algebra on 3N unknowns); for tests only.
///
/// Discretisation (N segments of length h = L/N, staggered):
///  - unknowns: the rotation R_k of segment k (k = 1..N, at arc length (k − ½)h); the clamps are
///    R_0 = I at t = 0 and R_{N+1} = R_b at t = L;
///  - centreline: segment k is the chord h·R_k e1, so p(L) = Σ_k h R_k e1 (inextensible,
///    unshearable, like the Kirchhoff model), constrained to p_b (3 equations);
///  - bending and twisting energy of joint k (between R_k and R_{k+1}, ℓ_k = h inside, h/2 at the
///    clamps): ½ Σ_i c_i (θ_k,i/ℓ_k − û_i)² ℓ_k with θ_k = log(R_kᵀ R_{k+1});
///  - the distributed load w (N/m, base frame) as a potential: −Σ_k h w·m_k, m_k the midpoint of
///    segment k, = −Σ_j h² (N − j + ½) w·R_j e1.
/// Perturbations R_k → R_k exp(δ̂_k). At a constrained critical point (∇E = Gᵀλ, G = ∂p(L)/∂δ)
/// stability is positive definiteness of the Hessian of E − λ·(p(L) − p_b) on the null space of
/// G. Derivatives are central finite differences of the local energy terms (each joint term
/// depends on two segments, each load / constraint term on one), so the Hessian is assembled
/// block-tridiagonally. The discrete equilibrium is found by Newton on the KKT system, started
/// from the continuous model's frames at the segment midpoints (O(h²) away).
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/wire_params.hpp"

namespace ftwire::rod::test {

struct OracleResult {
  bool ok = false;
  std::string error;
  double lambda_min = 0.0;       ///< smallest eigenvalue of the reduced Hessian, J/rad²
  double lambda_straight = 0.0;  ///< the same for the straight weightless rod of this N (scale)
  double gradient = 0.0;         ///< final KKT residual (dimensionless)
  int iterations = 0;
  /// λ_min / λ_straight: 1 for the straight unloaded rod, 0 at the stability boundary.
  [[nodiscard]] double normalised() const { return lambda_min / lambda_straight; }
};

class EnergyHessianOracle {
 public:
  EnergyHessianOracle(const WireParams& p, const Vec3& load, int segments)
      : p_(p), w_(load), n_(segments), h_(p.L / segments) {}

  /// `frames`: R at the segment midpoints (N of them, base frame) of an approximate equilibrium
  /// whose tip is b. Relaxes to the discrete equilibrium, then tests the reduced Hessian.
  OracleResult evaluate(std::vector<Mat3> frames, const Pose& b) const {
    OracleResult out;
    if (static_cast<int>(frames.size()) != n_) {
      out.error = "need one frame per segment";
      return out;
    }
    const Mat3 Rb = b.linear();
    const Vec3 pb = b.translation();
    const int nv = 3 * n_;
    Vec3 lambda = Vec3::Zero();
    Eigen::VectorXd grad;
    Eigen::MatrixXd H;
    Eigen::MatrixXd G;
    // Least-squares multiplier from the gradient of the energy alone.
    assemble(frames, Rb, Vec3::Zero(), grad, H, G);
    lambda = (G * G.transpose()).ldlt().solve(G * grad);
    double res = 0.0;
    for (int it = 0; it < 30; ++it) {
      assemble(frames, Rb, lambda, grad, H, G);
      const Vec3 gc = tip(frames) - pb;
      res = (grad.norm() * p_.L / p_.c(1)) + gc.norm() / p_.L;
      out.iterations = it;
      if (res < 1e-9) break;
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nv + 3, nv + 3);
      K.topLeftCorner(nv, nv) = H;
      K.topRightCorner(nv, 3) = -G.transpose();
      K.bottomLeftCorner(3, nv) = -G;
      Eigen::VectorXd rhs(nv + 3);
      rhs.head(nv) = -grad;
      rhs.tail(3) = gc;
      const Eigen::VectorXd d = K.partialPivLu().solve(rhs);
      if (!d.allFinite()) {
        out.error = "KKT solve failed";
        return out;
      }
      for (int k = 0; k < n_; ++k) frames[k] = frames[k] * geometry::exp_so3(d.segment<3>(3 * k));
      lambda += d.tail<3>();
    }
    out.gradient = res;
    if (res > 1e-6) {
      out.error = "the discrete equilibrium did not converge (residual " + std::to_string(res) + ")";
      return out;
    }
    out.lambda_min = reduced_min_eigenvalue(H, G);
    // Scale: the straight, weightless rod held straight (same N).
    std::vector<Mat3> straight(static_cast<std::size_t>(n_), Mat3::Identity());
    EnergyHessianOracle unloaded(WireParams{p_.c, p_.L, Vec3::Zero(), p_.radius}, Vec3::Zero(), n_);
    unloaded.assemble(straight, Mat3::Identity(), Vec3::Zero(), grad, H, G);
    out.lambda_straight = reduced_min_eigenvalue(H, G);
    out.ok = true;
    return out;
  }

 private:
  static double reduced_min_eigenvalue(const Eigen::MatrixXd& H, const Eigen::MatrixXd& G) {
    // Null space of G (3 × n) from the full QR of Gᵀ.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G.transpose());
    const Eigen::MatrixXd Q = qr.householderQ();
    const Eigen::MatrixXd Z = Q.rightCols(G.cols() - 3);
    const Eigen::MatrixXd Hr = Z.transpose() * H * Z;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Hr + Hr.transpose()),
                                                            Eigen::EigenvaluesOnly);
    return es.eigenvalues()(0);
  }

  [[nodiscard]] Vec3 tip(const std::vector<Mat3>& R) const {
    Vec3 p = Vec3::Zero();
    for (const Mat3& r : R) p += h_ * r.col(0);
    return p;
  }

  /// Energy of the joint between frames A and B at distance ℓ.
  [[nodiscard]] double joint(const Mat3& A, const Mat3& B, double ell) const {
    const Vec3 th = geometry::log_so3(A.transpose() * B);
    double e = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double d = th(i) / ell - p_.u_rest(i);
      e += 0.5 * p_.c(i) * d * d * ell;
    }
    return e;
  }

  /// Load potential plus −λ·(constraint) of segment j (1-based) with frame R.
  [[nodiscard]] double single(const Mat3& R, int j, const Vec3& lambda) const {
    const Vec3 t = R.col(0);
    return -h_ * h_ * (n_ - j + 0.5) * w_.dot(t) - h_ * lambda.dot(t);
  }

  /// Gradient and Hessian of E − λ·p(L) in the local coordinates δ, and G = ∂p(L)/∂δ.
  void assemble(const std::vector<Mat3>& R, const Mat3& Rb, const Vec3& lambda, Eigen::VectorXd& grad,
                Eigen::MatrixXd& H, Eigen::MatrixXd& G) const {
    const int nv = 3 * n_;
    grad = Eigen::VectorXd::Zero(nv);
    H = Eigen::MatrixXd::Zero(nv, nv);
    G = Eigen::MatrixXd::Zero(3, nv);
    const double eps = 1e-4;
    auto rot = [](const Mat3& M, const Vec3& d) { return Mat3(M * geometry::exp_so3(d)); };
    auto e6 = [&](int i) {
      Eigen::Matrix<double, 6, 1> v = Eigen::Matrix<double, 6, 1>::Zero();
      v(i) = 1.0;
      return v;
    };
    // Joints k = 0..N between R_k and R_{k+1} (R_0 = I, R_{N+1} = Rb fixed).
    for (int k = 0; k <= n_; ++k) {
      const bool a_free = k >= 1;
      const bool b_free = k + 1 <= n_;
      const Mat3 A = a_free ? R[k - 1] : Mat3::Identity();
      const Mat3 B = b_free ? R[k] : Rb;
      const double ell = (k == 0 || k == n_) ? 0.5 * h_ : h_;
      auto f = [&](const Eigen::Matrix<double, 6, 1>& d) {
        return joint(a_free ? rot(A, d.head<3>()) : A, b_free ? rot(B, d.tail<3>()) : B, ell);
      };
      int idx[6];
      for (int i = 0; i < 3; ++i) {
        idx[i] = a_free ? 3 * (k - 1) + i : -1;
        idx[3 + i] = b_free ? 3 * k + i : -1;
      }
      const double f0 = f(Eigen::Matrix<double, 6, 1>::Zero());
      for (int i = 0; i < 6; ++i) {
        if (idx[i] < 0) continue;
        const double fp = f(eps * e6(i));
        const double fm = f(-eps * e6(i));
        grad(idx[i]) += (fp - fm) / (2 * eps);
        H(idx[i], idx[i]) += (fp - 2 * f0 + fm) / (eps * eps);
        for (int j = i + 1; j < 6; ++j) {
          if (idx[j] < 0) continue;
          const double v = (f(eps * (e6(i) + e6(j))) - f(eps * (e6(i) - e6(j))) - f(eps * (e6(j) - e6(i))) +
                            f(-eps * (e6(i) + e6(j)))) /
                           (4 * eps * eps);
          H(idx[i], idx[j]) += v;
          H(idx[j], idx[i]) += v;
        }
      }
    }
    // Per-segment load and constraint terms; G analytic: ∂(h R e1)/∂δ = −h R ê1.
    for (int j = 1; j <= n_; ++j) {
      const Mat3& Rj = R[j - 1];
      auto f = [&](const Vec3& d) { return single(rot(Rj, d), j, lambda); };
      const double f0 = f(Vec3::Zero());
      const int o = 3 * (j - 1);
      for (int i = 0; i < 3; ++i) {
        const Vec3 ei = Vec3::Unit(i);
        const double fp = f(eps * ei);
        const double fm = f(-eps * ei);
        grad(o + i) += (fp - fm) / (2 * eps);
        H(o + i, o + i) += (fp - 2 * f0 + fm) / (eps * eps);
        for (int k = i + 1; k < 3; ++k) {
          const Vec3 ek = Vec3::Unit(k);
          const double v =
              (f(eps * (ei + ek)) - f(eps * (ei - ek)) - f(eps * (ek - ei)) + f(-eps * (ei + ek))) /
              (4 * eps * eps);
          H(o + i, o + k) += v;
          H(o + k, o + i) += v;
        }
      }
      G.block<3, 3>(0, o) = -h_ * Rj * geometry::hat(Vec3::UnitX());
    }
    // `single` carries −λ·p(L), so `grad` is the gradient of the Lagrangian E − λ·(p(L) − p_b)
    // (zero at a constrained critical point) and H its Hessian.
  }

  WireParams p_;
  Vec3 w_;
  int n_;
  double h_;
};

}  // namespace ftwire::rod::test
