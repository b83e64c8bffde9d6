#pragma once
/// @file Adapter rod::fit_shape → ModelWrenchFn for the calibration procedure. Header-only
/// (interface target ftwire::sensing_rod, defined only when common/rod provides ftwire::rod), so
/// that ftwire::sensing itself never depends on the rod model and the CLI, which links
/// ftwire::rod, can use it directly.
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"

namespace ftwire::sensing {

/// Fits the Kirchhoff model with parameters `params` to each marker set; `base` sets the fit
/// options (its seed is replaced by the procedure's warm start).
inline ModelWrenchFn make_rod_model_wrench(const rod::WireParams& params, const rod::FitOptions& base = {}) {
  return [params, base](const std::vector<Vec3>& markers, const std::optional<Vec6>& seed) {
    rod::FitOptions opt = base;
    opt.seed = seed;
    const rod::FitResult r = rod::fit_shape(params, markers, opt);
    ModelFit f;
    f.ok = r.ok;
    f.error = r.error;
    f.a = r.a;
    f.rms_m = r.rms;
    return f;
  };
}

}  // namespace ftwire::sensing
