#include "ftwire/planning/planner_factory.hpp"

#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <stdexcept>

namespace ftwire::planning {

namespace og = ompl::geometric;

const std::vector<std::string>& planner_names() {
  static const std::vector<std::string> names = {"RRTstar", "RRTConnect", "PRMstar", "BITstar"};
  return names;
}

bool is_optimising(const std::string& name) { return name != "RRTConnect"; }

ompl::base::PlannerPtr make_planner(const std::string& name, const ompl::base::SpaceInformationPtr& si,
                                    const PlannerConfig& config) {
  if (name == "RRTstar") {
    auto p = std::make_shared<og::RRTstar>(si);
    p->setRange(config.range);
    p->setGoalBias(config.goal_bias);
    return p;
  }
  if (name == "RRTConnect") {
    auto p = std::make_shared<og::RRTConnect>(si);
    p->setRange(config.range);
    return p;
  }
  if (name == "PRMstar") return std::make_shared<og::PRMstar>(si);
  if (name == "BITstar") return std::make_shared<og::BITstar>(si);
  std::string list;
  for (const auto& n : planner_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown planner '" + name + "' (" + list + ")");
}

}  // namespace ftwire::planning
