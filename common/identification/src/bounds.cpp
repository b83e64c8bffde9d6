#include "ftwire/identification/bounds.hpp"

#include <cmath>
#include <sstream>

namespace ftwire::identification {

std::optional<std::string> Bounds::validate() const {
  const char* names[] = {"c1", "c2", "c3"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c_min[i]) || !std::isfinite(c_max[i]) || c_min[i] <= 0.0 || c_min[i] >= c_max[i]) {
      std::ostringstream os;
      os << "bounds: need 0 < " << names[i] << "_min < " << names[i] << "_max, got [" << c_min[i] << ", "
         << c_max[i] << "] N·m²";
      return os.str();
    }
  }
  if (!std::isfinite(L_min) || !std::isfinite(L_max) || L_min <= 0.0 || L_min >= L_max) {
    std::ostringstream os;
    os << "bounds: need 0 < L_min < L_max, got [" << L_min << ", " << L_max << "] m";
    return os.str();
  }
  return std::nullopt;
}

Parameterisation::Parameterisation(const Bounds& b, bool round) : round_(round) {
  const int d = dimension();
  lower_.resize(d);
  upper_.resize(d);
  lower_[0] = std::log(b.c_min[0]);
  upper_[0] = std::log(b.c_max[0]);
  if (round_) {
    lower_[1] = std::log(std::max(b.c_min[1], b.c_min[2]));
    upper_[1] = std::log(std::min(b.c_max[1], b.c_max[2]));
  } else {
    lower_[1] = std::log(b.c_min[1]);
    upper_[1] = std::log(b.c_max[1]);
    lower_[2] = std::log(b.c_min[2]);
    upper_[2] = std::log(b.c_max[2]);
  }
  lower_[d - 1] = std::log(b.L_min);
  upper_[d - 1] = std::log(b.L_max);
}

Eigen::Vector4d Parameterisation::eta(const Eigen::VectorXd& th) const {
  if (round_) return {std::exp(th[0]), std::exp(th[1]), std::exp(th[1]), std::exp(th[2])};
  return {std::exp(th[0]), std::exp(th[1]), std::exp(th[2]), std::exp(th[3])};
}

Eigen::VectorXd Parameterisation::theta(const Eigen::Vector4d& e) const {
  Eigen::VectorXd th(dimension());
  th[0] = std::log(e[0]);
  if (round_) {
    th[1] = 0.5 * (std::log(e[1]) + std::log(e[2]));
    th[2] = std::log(e[3]);
  } else {
    th[1] = std::log(e[1]);
    th[2] = std::log(e[2]);
    th[3] = std::log(e[3]);
  }
  return th;
}

rod::WireParams Parameterisation::params(const Eigen::VectorXd& th) const {
  const Eigen::Vector4d e = eta(th);
  rod::WireParams p;
  p.c = e.head<3>();
  p.L = e[3];
  return p;
}

Eigen::MatrixXd Parameterisation::eta_jacobian(const Eigen::VectorXd& th) const {
  const Eigen::Vector4d e = eta(th);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(4, dimension());
  if (round_) {
    D(0, 0) = e[0];
    D(1, 1) = e[1];
    D(2, 1) = e[2];
    D(3, 2) = e[3];
  } else {
    for (int i = 0; i < 4; ++i) D(i, i) = e[i];
  }
  return D;
}

Eigen::VectorXd Parameterisation::from_unit(const Eigen::VectorXd& u) const {
  return lower_ + (upper_ - lower_).cwiseProduct(u);
}

Eigen::VectorXd Parameterisation::to_unit(const Eigen::VectorXd& th) const {
  return (th - lower_).cwiseQuotient(upper_ - lower_);
}

Eigen::VectorXd Parameterisation::clamp(const Eigen::VectorXd& th) const {
  return th.cwiseMax(lower_).cwiseMin(upper_);
}

}  // namespace ftwire::identification
