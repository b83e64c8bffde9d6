# ftwire-plan: PlanRequest → PlanResult over DDS, with ftwire::planning (OMPL + FCL).
if(NOT TARGET ftwire_planning OR NOT TARGET ftwire_rod)
  return()
endif()
ftwire_add_executable(ftwire-plan SOURCES main.cpp plan_service.cpp
  DEPS ftwire::service ftwire::planning ftwire::bridge ftwire::dds ftwire::rod spdlog::spdlog Threads::Threads)
target_include_directories(ftwire-plan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# goal_encoder: FILE (an SnCAE of `ftwire learn train`) only with LibTorch (the learning library).
if(TARGET ftwire_learning)
  target_link_libraries(ftwire-plan PRIVATE ftwire::learning)
  target_compile_definitions(ftwire-plan PRIVATE FTWIRE_HAVE_LEARNING=1)
endif()
install(TARGETS ftwire-plan RUNTIME DESTINATION bin)
