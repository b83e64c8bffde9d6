// Single-call driver for load-independent instruction counts of the rod benchmarks:
//   valgrind --tool=callgrind --toggle-collect='ftwire::rod::forward*' bench_rod_count shape
// (or fit / shoot with --toggle-collect='ftwire::rod::fit_shape*' / 'ftwire::rod::shoot*').
// Arguments: shape | shape_moderate | jac | jac_moderate | shoot | fit. Same inputs as bench_rod.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "ftwire/geometry/se3.hpp"
#include "ftwire/rod/forward.hpp"
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/rod/shooting.hpp"
#include "ftwire/rod/stability.hpp"

using namespace ftwire::rod;

int main(int argc, char** argv) {
  const char* what = argc > 1 ? argv[1] : "shape";
  const WireParams p;
  Vec6 strong;
  strong << -0.06, 0.35, 0.63, -3.3, 0.7, -0.36;
  Vec6 moderate;
  moderate << 0.03, 0.1, 0.05, -0.6, 0.4, -0.2;
  ForwardOptions o;
  o.points = 100;
  double sink = 0.0;
  if (std::strncmp(what, "shape", 5) == 0) {
    o.jacobian = false;
    o.stability = false;
    o.self_intersection = false;
    const ForwardResult r = forward(p, std::strcmp(what, "shape") == 0 ? strong : moderate, o);
    sink = r.points.back().norm();
  } else if (std::strncmp(what, "jac", 3) == 0) {
    const ForwardResult r = forward(p, std::strcmp(what, "jac") == 0 ? strong : moderate, o);
    sink = r.jacobian.norm();
  } else if (std::strcmp(what, "shoot") == 0) {
    const Pose b = forward(p, moderate).tip;
    Vec6 seed = moderate;
    const double s[6] = {1.05, 0.95, 1.05, 0.95, 1.05, 0.95};
    for (int i = 0; i < 6; ++i) seed(i) *= s[i];
    sink = shoot(p, b, seed).residual;
  } else if (std::strcmp(what, "accuracy") == 0) {
    // README error table: default fixed-step paths (old kLieRk4 rule, new kLieRk6 rule)
    // against CVODE at rtol 1e-10, m = 100 points: max position error along the rod / L,
    // max frame error (Frobenius), dimensionless J(L) relative error.
    const Vec6 table[6] = {moderate,
                           (Vec6() << 0.3, -0.2, 0.4, -2.0, 1.0, 0.7).finished(),
                           strong,
                           (Vec6() << -0.09, -0.67, -0.42, -4.2, 0.37, 3.6).finished(),
                           (Vec6() << 0.2, 0.05, -0.1, 1.5, -0.3, 0.2).finished(),
                           (Vec6() << 2.0, 0.3, -0.4, -1.0, 2.0, 0.5).finished()};
    for (const Vec6& a : table) {
      ForwardOptions ref;
      ref.points = 100;
      ref.frames = true;
      ref.stability = false;
      ref.self_intersection = false;
      ref.integrator = Integrator::kCvode;
      ref.rtol = 1e-10;
      ref.atol = 1e-12;
      ref.steps = 99 * 8;
      const ForwardResult r0 = forward(p, a, ref);
      std::printf("a = (%g %g %g %g %g %g)  lambda %.2f\n", a(0), a(1), a(2), a(3), a(4), a(5),
                  load_scale(p, a));
      for (Integrator integ : {Integrator::kLieRk4, Integrator::kLieRk6}) {
        ForwardOptions oo = ref;
        oo.integrator = integ;
        oo.steps = 0;
        oo.frames = false;
        const ForwardResult r = forward(p, a, oo);
        oo.frames = true;
        const ForwardResult rf = forward(p, a, oo);
        double ep = 0.0;
        double er = 0.0;
        for (std::size_t k = 0; k < r.points.size(); ++k)
          ep = std::max(ep, (r.points[k] - r0.points[k]).norm());
        for (std::size_t k = 0; k < rf.frames.size(); ++k)
          er = std::max(er, (rf.frames[k] - r0.frames[k]).norm());
        const double ej = dimensionless_jacobian(p, r.jacobian - r0.jacobian).norm() /
                          dimensionless_jacobian(p, r0.jacobian).norm();
        std::printf("  %s steps %4d  pos/L %.2e  frame %.2e  J %.2e\n",
                    integ == Integrator::kLieRk4 ? "rk4" : "rk6", r.steps, ep / p.L, er, ej);
      }
      ForwardOptions shape = ref;  // shape only: the default_steps_shape() rule
      shape.integrator = Integrator::kLieRk6;
      shape.steps = 0;
      shape.frames = false;
      shape.jacobian = false;
      const ForwardResult rs = forward(p, a, shape);
      double es = 0.0;
      for (std::size_t k = 0; k < rs.points.size(); ++k)
        es = std::max(es, (rs.points[k] - r0.points[k]).norm());
      std::printf("  rk6 shape only steps %4d  pos/L %.2e\n", rs.steps, es / p.L);
    }
  } else if (std::strcmp(what, "fit") == 0) {
    ForwardOptions o11;
    o11.points = 11;
    const ForwardResult r = forward(p, strong, o11);
    FitOptions fo;
    fo.ordered = true;
    sink = fit_shape(p, r.points, fo).rms;
  }
  std::printf("%.17g\n", sink);
  return 0;
}
