# Simulated world: gravity-loaded wire, F/T sensor, motion capture, arms, obstacles (DESIGN.md §5).
file(GLOB FTWIRE_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
ftwire_add_library(sim
  SOURCES ${FTWIRE_SIM_SOURCES}
  DEPS ftwire::geometry ftwire::rod ftwire::random Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
# Obstacle contact needs common/collision; without it the World ignores scenes (and says so).
if(TARGET ftwire::collision)
  target_link_libraries(ftwire_sim PUBLIC ftwire::collision)
  target_compile_definitions(ftwire_sim PUBLIC FTWIRE_SIM_HAVE_COLLISION=1)
endif()

# In-process recordings of the simulated world through the robot-side sensing pipeline
# (recording.hpp: `ftwire calibrate --sim`, accuracy and collision studies). Header-only, so
# that neither ftwire::sim nor ftwire::sensing depends on the other.
add_library(ftwire_sim_recording INTERFACE)
add_library(ftwire::sim_recording ALIAS ftwire_sim_recording)
target_link_libraries(ftwire_sim_recording INTERFACE ftwire::sim ftwire::sensing ftwire::rod)

# Simulated datasets in the recording layout (dataset_walk.hpp: `ftwire dataset --sim`).
# Header-only for the same reason; needs ftwire::dataset (common/dataset).
if(TARGET ftwire_dataset)
  add_library(ftwire_sim_dataset INTERFACE)
  add_library(ftwire::sim_dataset ALIAS ftwire_sim_dataset)
  target_link_libraries(ftwire_sim_dataset INTERFACE ftwire::sim_recording ftwire::dataset ftwire::estimation)
endif()
