# ftwire-sensing: raw F/T (sim topic or ATI Net F/T) → WireState, via common/sensing.
if(NOT TARGET ftwire_estimation)
  return()
endif()
ftwire_add_executable(ftwire-sensing SOURCES main.cpp sensing_service.cpp
  DEPS ftwire::service ftwire::sensing ftwire::estimation ftwire::dds yaml-cpp)
install(TARGETS ftwire-sensing RUNTIME DESTINATION bin)
