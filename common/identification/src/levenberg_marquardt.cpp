#include "ftwire/identification/levenberg_marquardt.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

namespace ftwire::identification {

bool finite_difference_jacobian(const ResidualFunction& f, const Eigen::VectorXd& theta,
                                const Eigen::VectorXd& r0, const Eigen::VectorXd& upper, double step,
                                Eigen::MatrixXd& J, int* evaluations) {
  const int d = static_cast<int>(theta.size());
  J.resize(r0.size(), d);
  Eigen::VectorXd r;
  for (int k = 0; k < d; ++k) {
    Eigen::VectorXd x = theta;
    double h = (theta[k] + step <= upper[k]) ? step : -step;
    x[k] += h;
    bool ok = f(x, r);
    if (evaluations) ++*evaluations;
    if (!ok) {  // try the other side
      h = -h;
      x[k] = theta[k] + h;
      ok = f(x, r);
      if (evaluations) ++*evaluations;
    }
    if (!ok || r.size() != r0.size()) return false;
    J.col(k) = (r - r0) / h;
  }
  return true;
}

LmResult levenberg_marquardt(const ResidualFunction& f, const Eigen::VectorXd& theta0,
                             const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                             const LmOptions& opt) {
  LmResult out;
  Eigen::VectorXd x = theta0.cwiseMax(lower).cwiseMin(upper);
  Eigen::VectorXd r;
  ++out.evaluations;
  if (!f(x, r)) {
    out.reason = "residuals cannot be evaluated at the start point";
    out.theta = x;
    return out;
  }
  out.ok = true;
  double cost = r.squaredNorm();
  double lambda = opt.initial_lambda;
  Eigen::MatrixXd J;
  bool have_jacobian = false;
  out.reason = "max_iterations";
  const int d = static_cast<int>(x.size());
  Eigen::VectorXd rn;
  bool stop = false;
  for (int it = 0; it < opt.max_iterations && !stop; ++it) {
    out.iterations = it + 1;
    if (!have_jacobian) {
      if (!finite_difference_jacobian(f, x, r, upper, opt.fd_step, J, &out.evaluations)) {
        out.reason = "jacobian cannot be evaluated";
        break;
      }
      have_jacobian = true;
    }
    const Eigen::VectorXd g = J.transpose() * r;
    const Eigen::MatrixXd A = J.transpose() * J;
    if (g.lpNorm<Eigen::Infinity>() < opt.gradient_tolerance * std::max(1.0, cost)) {
      out.converged = true;
      out.reason = "gradient";
      break;
    }
    const double dmax = std::max(A.diagonal().maxCoeff(), 1e-300);
    for (;;) {
      Eigen::MatrixXd H = A;
      for (int k = 0; k < d; ++k) H(k, k) += lambda * std::max(A(k, k), 1e-12 * dmax);
      const Eigen::VectorXd dx = H.ldlt().solve(-g);
      const Eigen::VectorXd xn = (x + dx).cwiseMax(lower).cwiseMin(upper);
      const double step = (xn - x).lpNorm<Eigen::Infinity>();
      if (!dx.allFinite() || step < opt.step_tolerance) {
        out.converged = true;
        out.reason = "step";
        stop = true;
        break;
      }
      ++out.evaluations;
      if (f(xn, rn) && rn.squaredNorm() < cost) {
        const double new_cost = rn.squaredNorm();
        const double rel = (cost - new_cost) / std::max(cost, 1e-300);
        x = xn;
        r = rn;
        cost = new_cost;
        have_jacobian = false;
        lambda = std::max(lambda * 0.1, 1e-12);
        if (rel < opt.cost_tolerance) {
          out.converged = true;
          out.reason = "cost";
          stop = true;
        }
        break;
      }
      lambda *= 10.0;
      if (lambda > 1e12) {
        out.reason = "lambda";
        stop = true;
        break;
      }
    }
  }
  if (!have_jacobian) {
    if (!finite_difference_jacobian(f, x, r, upper, opt.fd_step, J, &out.evaluations)) {
      out.converged = false;
      out.reason = "jacobian cannot be evaluated at the optimum";
      J = Eigen::MatrixXd::Zero(r.size(), d);
    }
  }
  out.theta = x;
  out.r = r;
  out.cost = cost;
  out.jacobian = J;
  return out;
}

}  // namespace ftwire::identification
