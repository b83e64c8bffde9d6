/// ftwire-identify: wire state + arm state → online estimate of the wire parameters (latched).
#include "identify_service.hpp"

int main(int argc, char** argv) {
  ftwire::services::IdentifyService service;
  return ftwire::service::run_service(service, argc, argv);
}
