/// ftwire-arm: closed-loop control of the second gripper on F/T feedback (DESIGN.md §1).
#include "arm_service.hpp"

int main(int argc, char** argv) {
  ftwire::arm::ArmService service;
  return ftwire::service::run_service(service, argc, argv);
}
