#pragma once
/// @file SUNDIALS CVODE (Adams–Moulton, fixed-point corrector) integration of the rod ODEs:
/// the adaptive reference against which the fixed-step Lie-group RK4 is checked.
///
/// State vector: R (9, column-major), p (3), μ (6), with variational equations M (36) and
/// J (36), and last the energy E (1); optional distributed load w (N/m, base frame; ode.hpp). R is integrated
/// as a plain matrix (R' = R û) and projected back onto SO(3) at each output. Absolute tolerances are per
/// component, atol × the natural scale of the component (L for positions, c2/L and c2/L² for torques and
/// forces, the matching ratios for M and J), so that (rtol, atol) mean the same thing for every wire.
#include <memory>
#include <string>

#include "ftwire/rod/integrator.hpp"

namespace ftwire::rod {

class CvodeIntegrator {
 public:
  /// Starts at s0 (s0.t is the initial arc length); `load` = w (N/m, base wire frame).
  CvodeIntegrator(const WireParams& p, const RodState& s0, bool variational, double rtol, double atol,
                  const Vec3& load = Vec3::Zero());
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Integrates to arc length t_out (m) ≥ the last output and writes the state into s.
  /// Returns false (see error()) if CVODE fails.
  bool advance_to(double t_out, RodState& s);
  [[nodiscard]] const std::string& error() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ftwire::rod
