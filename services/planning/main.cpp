/// ftwire-plan: motion planning in the wire's configuration space over DDS (DESIGN.md §1).
#include "plan_service.hpp"

int main(int argc, char** argv) {
  ftwire::planning_service::PlanService service;
  return ftwire::service::run_service(service, argc, argv);
}
