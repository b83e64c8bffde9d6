ftwire_add_library(rod
  SOURCES
    src/wire_params.cpp
    src/metric.cpp
    src/stability.cpp
    src/forward.cpp
    src/loaded_step.cpp
    src/integrator.cpp
    src/shooting.cpp
    src/shape_fit.cpp
    src/cvode_integrator.cpp
    src/self_intersection.cpp
    src/closest_point.cpp
  DEPS ftwire::geometry Eigen3::Eigen
  PRIVATE_DEPS SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared)
