#include "ftwire/sensing/rod_model_wrench.hpp"

namespace ftwire::sensing {

ModelWrenchFn make_rod_model_wrench(const rod::WireParams& params, const rod::FitOptions& base) {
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
