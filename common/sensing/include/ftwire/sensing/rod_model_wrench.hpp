#pragma once
/// @file Adapter rod::fit_shape → ModelWrenchFn for the calibration procedure. Lives in the
/// separate target ftwire::sensing_rod, built only when common/rod provides ftwire::rod, so
/// that ftwire::sensing itself never depends on the rod model.
#include "ftwire/rod/shape_fit.hpp"
#include "ftwire/sensing/calibration_procedure.hpp"

namespace ftwire::sensing {

/// Fits the Kirchhoff model with parameters `params` to each marker set; `base` sets the fit
/// options (its seed is replaced by the procedure's warm start).
ModelWrenchFn make_rod_model_wrench(const rod::WireParams& params, const rod::FitOptions& base = {});

}  // namespace ftwire::sensing
