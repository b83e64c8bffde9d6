# ftwire-shape: WireState (+ latched WireParams) → WireShape, shape marker, model residual,
# collision events, via common/estimation and common/sensing.
if(NOT TARGET ftwire_estimation OR NOT TARGET ftwire_control)
  return()
endif()
ftwire_add_executable(ftwire-shape SOURCES main.cpp shape_service.cpp
  DEPS ftwire::service ftwire::estimation ftwire::sensing ftwire::control ftwire::rod ftwire::dds)
install(TARGETS ftwire-shape RUNTIME DESTINATION bin)
