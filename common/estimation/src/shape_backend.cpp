#include "ftwire/estimation/shape_backend.hpp"

#include <stdexcept>

#include "ftwire/estimation/analytic_backend.hpp"

namespace ftwire::estimation {

std::optional<std::string> ShapeOptions::validate() const {
  if (points < 2 || points > 100000)
    return "points: must be in [2, 100000] (got " + std::to_string(points) + ")";
  if (steps < 0) return "steps: must be >= 0 (got " + std::to_string(steps) + ")";
  return std::nullopt;
}

std::unique_ptr<ShapeBackend> make_backend(const std::string& name, const rod::WireParams& params,
                                           const ShapeOptions& options, std::string& error) {
  if (name != "analytic") {
    error = "unknown shape backend '" + name + "' (expected: analytic)";
    return nullptr;
  }
  try {
    return std::make_unique<AnalyticBackend>(params, options);
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return nullptr;
  }
}

}  // namespace ftwire::estimation
