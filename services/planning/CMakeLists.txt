# ftwire-plan: PlanRequest → PlanResult over DDS, with ftwire::planning (OMPL + FCL).
if(NOT TARGET ftwire_planning OR NOT TARGET ftwire_rod)
  return()
endif()
ftwire_add_executable(ftwire-plan SOURCES main.cpp plan_service.cpp
  DEPS ftwire::service ftwire::planning ftwire::bridge ftwire::dds ftwire::rod spdlog::spdlog Threads::Threads)
target_include_directories(ftwire-plan PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
install(TARGETS ftwire-plan RUNTIME DESTINATION bin)
