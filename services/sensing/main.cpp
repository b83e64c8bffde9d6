/// ftwire-sensing: raw F/T wrench → calibrated wire state a (WireState) at sensor rate.
#include "sensing_service.hpp"

int main(int argc, char** argv) {
  ftwire::services::SensingService service;
  return ftwire::service::run_service(service, argc, argv);
}
