# ftwire-shape: WireState (+ latched WireParams) → WireShape, shape marker, model residual,
# collision events, via common/estimation and common/sensing.
if(NOT TARGET ftwire_estimation OR NOT TARGET ftwire_control)
  return()
endif()
ftwire_add_executable(ftwire-shape SOURCES main.cpp shape_service.cpp
  DEPS ftwire::service ftwire::estimation ftwire::sensing ftwire::control ftwire::rod ftwire::dds)
# backend: learned (a model of `ftwire learn train`) only with LibTorch (the learning library).
if(TARGET ftwire_learning)
  target_link_libraries(ftwire-shape PRIVATE ftwire::learning)
  target_compile_definitions(ftwire-shape PRIVATE FTWIRE_HAVE_LEARNING=1)
endif()
install(TARGETS ftwire-shape RUNTIME DESTINATION bin)
