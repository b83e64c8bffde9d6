# ftwire-identify: WireState + ArmState → WireParams (latched), via common/identification.
if(NOT TARGET ftwire_identification)
  return()
endif()
ftwire_add_executable(ftwire-identify SOURCES main.cpp identify_service.cpp
  DEPS ftwire::service ftwire::identification ftwire::estimation ftwire::dds nlohmann_json::nlohmann_json)
install(TARGETS ftwire-identify RUNTIME DESTINATION bin)
