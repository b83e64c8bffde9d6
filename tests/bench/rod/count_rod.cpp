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
    // Error table of the fixed-step integrator against CVODE (rtol 1e-12): steps = f·λ.
    const Vec6 hard[4] = {(Vec6() << 0.3, -0.2, 0.4, -2.0, 1.0, 0.7).finished(), strong,
                          (Vec6() << -0.09, -0.67, -0.42, -4.2, 0.37, 3.6).finished(),
                          (Vec6() << 0.2, 0.05, -0.1, 1.5, -0.3, 0.2).finished()};
    for (const Vec6& a : hard) {
      ForwardOptions ref;
      ref.points = 2;
      ref.stability = false;
      ref.self_intersection = false;
      ref.integrator = Integrator::kCvode;
      ref.rtol = 1e-12;
      ref.atol = 1e-14;
      const ForwardResult r0 = forward(p, a, ref);
      const double lambda = load_scale(p, a);
      std::printf("lambda %.2f default %d\n", lambda, default_steps(p, a));
      for (double f : {8.0, 12.0, 16.0, 20.0, 24.0}) {
        ForwardOptions oo = ref;
        oo.integrator = Integrator::kLieRk4;
        oo.steps = static_cast<int>(std::ceil(f * lambda));
        const ForwardResult r = forward(p, a, oo);
        const auto e = ftwire::geometry::pose_error(r0.tip, r.tip);
        const double ej = dimensionless_jacobian(p, r.jacobian - r0.jacobian).norm() /
                          dimensionless_jacobian(p, r0.jacobian).norm();
        std::printf("  f %4.0f steps %5d  rot %.2e  trans/L %.2e  J %.2e\n", f, oo.steps, e.rotation_rad,
                    e.translation_m / p.L, ej);
      }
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
