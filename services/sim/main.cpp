/// ftwire-sim: the simulated world on DDS (see sim_service.hpp).
#include "sim_service.hpp"

int main(int argc, char** argv) {
  ftwire::services::SimService service;
  return ftwire::service::run_service(service, argc, argv);
}
