# Collision checks of the wire (capsule chain) against obstacles with FCL; scenes in YAML.
# FCL and yaml-cpp are imported targets, so their headers are included as SYSTEM.
ftwire_add_library(collision
  SOURCES src/scene.cpp src/checker.cpp
  DEPS ftwire::geometry Eigen3::Eigen
  PRIVATE_DEPS fcl yaml-cpp ftwire::text)
