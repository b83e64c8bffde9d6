#pragma once
/// @file Planner selection by name.
#include <ompl/base/Planner.h>

#include <string>
#include <vector>

#include "ftwire/planning/config.hpp"

namespace ftwire::planning {

/// Names accepted by make_planner: RRTstar (default), RRTConnect, PRMstar, BITstar.
const std::vector<std::string>& planner_names();

/// OMPL planner `name` on si, configured from config (range for the RRTs).
/// @throws std::invalid_argument "unknown planner 'X' (RRTstar, RRTConnect, PRMstar, BITstar)".
ompl::base::PlannerPtr make_planner(const std::string& name, const ompl::base::SpaceInformationPtr& si,
                                    const PlannerConfig& config);

/// True for planners that optimise the objective (and so use PlannerConfig::refine_time).
bool is_optimising(const std::string& name);

}  // namespace ftwire::planning
