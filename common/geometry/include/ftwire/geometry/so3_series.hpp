#pragma once
/// @file Coefficients of the SO(3)/SE(3) exponential, accurate to round-off for every angle.
///
/// exp(ŵ) = I + A ŵ + B ŵ², V(w) = I + B ŵ + C ŵ² (left Jacobian, translation of exp_se3),
/// with θ = |w| (rad), A = sin θ/θ, B = (1 − cos θ)/θ², C = (θ − sin θ)/θ³.
/// Below θ = 0.25 rad the Taylor series (truncation < 1e-17) is used: it is both more
/// accurate than the closed forms (no cancellation) and cheaper (no trigonometric call),
/// which matters in the rod integrators where every step's increment is small.
#include <cmath>

namespace ftwire::geometry {

struct So3Coefficients {
  double A = 1.0;        ///< sin θ / θ
  double B = 0.5;        ///< (1 − cos θ) / θ²
  double C = 1.0 / 6.0;  ///< (θ − sin θ) / θ³
};

/// Coefficients for θ² = |w|² (rad²).
inline So3Coefficients so3_coefficients(double theta2) {
  So3Coefficients k;
  if (theta2 < 0.0625) {
    const double x = theta2;
    k.A = 1.0 + x * (-1.0 / 6.0 + x * (1.0 / 120.0 +
                                       x * (-1.0 / 5040.0 + x * (1.0 / 362880.0 + x * (-1.0 / 39916800.0)))));
    k.B = 0.5 +
          x * (-1.0 / 24.0 +
               x * (1.0 / 720.0 + x * (-1.0 / 40320.0 + x * (1.0 / 3628800.0 + x * (-1.0 / 479001600.0)))));
    k.C =
        1.0 / 6.0 +
        x * (-1.0 / 120.0 +
             x * (1.0 / 5040.0 + x * (-1.0 / 362880.0 + x * (1.0 / 39916800.0 + x * (-1.0 / 6227020800.0)))));
  } else {
    const double th = std::sqrt(theta2);
    const double s = std::sin(th);
    const double c = std::cos(th);
    k.A = s / th;
    k.B = (1.0 - c) / theta2;
    k.C = (th - s) / (theta2 * th);
  }
  return k;
}

}  // namespace ftwire::geometry
