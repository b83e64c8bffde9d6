# Motion planning in the wire's configuration space A (OMPL), with FCL collision checks.
ftwire_add_library(planning
  SOURCES src/config.cpp src/state_space.cpp src/validity.cpp src/motion_validator.cpp
          src/planner_factory.cpp src/goal.cpp src/planner.cpp src/problem.cpp src/seeded_rrtstar.cpp
          src/pose_map.cpp
  DEPS ftwire::collision ftwire::geometry ftwire::ompl Eigen3::Eigen
  PRIVATE_DEPS yaml-cpp)
# Only the rod library's headers are needed by the core (WireModel interface); the analytic model
# (make_rod_model) is added once ftwire::rod exists. common/rod is configured after this folder,
# so decide at the end of the top-level configure.
target_include_directories(ftwire_planning PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../rod/include)
function(_ftwire_planning_link_rod dir)
  if(TARGET ftwire_rod)
    target_sources(ftwire_planning PRIVATE ${dir}/src/rod_model.cpp)
    target_link_libraries(ftwire_planning PUBLIC ftwire_rod)
    target_compile_definitions(ftwire_planning PUBLIC FTWIRE_PLANNING_HAS_ROD=1)
    # The shape fit is a later stage of common/rod: use it once the rod library compiles it.
    get_target_property(_rod_sources ftwire_rod SOURCES)
    if(_rod_sources MATCHES "shape_fit")
      target_compile_definitions(ftwire_planning PUBLIC FTWIRE_ROD_HAS_SHAPE_FIT=1)
    endif()
    target_sources(ftwire_planning PRIVATE ${dir}/src/heavy_problem.cpp)
  endif()
endfunction()
# Arguments of a deferred call are expanded when it runs: bake the folder in now.
cmake_language(EVAL CODE
  "cmake_language(DEFER DIRECTORY \"${CMAKE_SOURCE_DIR}\" CALL _ftwire_planning_link_rod \"${CMAKE_CURRENT_SOURCE_DIR}\")")
