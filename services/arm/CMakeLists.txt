# ftwire-arm: closed-loop wire controller on F/T feedback (library ftwire::control) over DDS.
if(NOT TARGET ftwire_control)
  return()
endif()
ftwire_add_executable(ftwire-arm SOURCES main.cpp arm_config.cpp dds_driver.cpp pose_stamped_driver.cpp arm_service.cpp
  DEPS ftwire::service ftwire::control ftwire::estimation ftwire::dds Threads::Threads)
target_include_directories(ftwire-arm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
install(TARGETS ftwire-arm RUNTIME DESTINATION bin)
