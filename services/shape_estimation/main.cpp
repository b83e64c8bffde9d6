/// ftwire-shape: wire state a (+ wire parameters) → live wire shape, model residual, collisions.
#include "shape_service.hpp"

int main(int argc, char** argv) {
  ftwire::services::ShapeService service;
  return ftwire::service::run_service(service, argc, argv);
}
