#include "ftwire/rod/metric.hpp"

#include <cmath>

namespace ftwire::rod {

Vec6 normalise(const WireParams& p, const Vec6& a) {
  Vec6 r;
  r.head<3>() = a.head<3>() * (p.L / p.c(1));
  r.tail<3>() = a.tail<3>() * (p.L * p.L / p.c(1));
  return r;
}

Vec6 denormalise(const WireParams& p, const Vec6& a_hat) {
  Vec6 r;
  r.head<3>() = a_hat.head<3>() * (p.c(1) / p.L);
  r.tail<3>() = a_hat.tail<3>() * (p.c(1) / (p.L * p.L));
  return r;
}

double distance(const WireParams& p, const Vec6& a, const Vec6& b) {
  return (normalise(p, a) - normalise(p, b)).norm();
}

}  // namespace ftwire::rod
