#include "ftwire/estimation/shape_backend.hpp"

#include <cmath>
#include <stdexcept>

#include "ftwire/estimation/analytic_backend.hpp"
#include "ftwire/estimation/loaded_backend.hpp"

namespace ftwire::estimation {

std::optional<std::string> ShapeOptions::validate() const {
  if (points < 2 || points > 100000)
    return "points: must be in [2, 100000] (got " + std::to_string(points) + ")";
  if (steps < 0) return "steps: must be >= 0 (got " + std::to_string(steps) + ")";
  if (!(line_density_kg_m >= 0.0) || !std::isfinite(line_density_kg_m))
    return "line_density_kg_m: must be >= 0 and finite (kg/m)";
  if (!gravity_base.allFinite()) return "gravity_base: must be finite (m/s²)";
  return std::nullopt;
}

std::unique_ptr<ShapeBackend> make_backend(const std::string& name, const rod::WireParams& params,
                                           const ShapeOptions& options, std::string& error) {
  if (name != "analytic" && name != "loaded") {
    error = "unknown shape backend '" + name + "' (expected: analytic, loaded)";
    return nullptr;
  }
  try {
    if (name == "loaded") return std::make_unique<LoadedBackend>(params, options);
    return std::make_unique<AnalyticBackend>(params, options);
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return nullptr;
  }
}

}  // namespace ftwire::estimation
