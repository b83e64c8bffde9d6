#pragma once
/// @file Planning goals: a wrench, or a goal shape turned into a wrench.
#include <optional>
#include <string>
#include <vector>

#include "ftwire/planning/model.hpp"

namespace ftwire::planning {

struct GoalSpec {
  enum class Kind { kWrench, kShape };
  Kind kind = Kind::kWrench;
  Vec6 wrench = Vec6::Zero();      ///< kWrench: goal a (SI, base wire frame)
  std::vector<Vec3> shape;         ///< kShape: goal centreline points, base first, base frame, m
  std::optional<Vec6> shape_seed;  ///< kShape: optional warm start of the fit (SI)
  double max_fit_rms = 0.005;      ///< kShape: a fit worse than this (m RMS) is refused

  static GoalSpec from_wrench(const Vec6& a);
  static GoalSpec from_shape(std::vector<Vec3> points, std::optional<Vec6> seed = std::nullopt);
};

struct ResolvedGoal {
  bool ok = false;
  std::string error;      ///< one line, e.g. "goal shape fit failed: rms 12.3 mm > 5.0 mm"
  Vec6 a = Vec6::Zero();  ///< goal wrench, SI
  double fit_rms = 0.0;   ///< kShape: RMS of the fit, m
  std::string source;     ///< "wrench", "shape fit", "encoder <name>", "encoder <name> + shape fit"
};

/// Resolves the goal to a wrench. For a shape: the encoder (if given) proposes a, which seeds the
/// model's shape fit; without an encoder the fit starts from goal.shape_seed or its global stage.
ResolvedGoal resolve_goal(const GoalSpec& goal, const WireModel& model,
                          const ShapeEncoder* encoder = nullptr);

}  // namespace ftwire::planning
