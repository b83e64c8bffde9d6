ftwire_add_executable(ftwire-sim SOURCES main.cpp sim_service.cpp DEPS ftwire::service ftwire::sim ftwire::bridge)
install(TARGETS ftwire-sim RUNTIME DESTINATION bin)
