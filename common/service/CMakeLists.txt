ftwire_add_library(service SOURCES src/service.cpp src/logging.cpp
  DEPS ftwire::dds ftwire::config CLI11::CLI11 spdlog::spdlog)
target_include_directories(ftwire_service PRIVATE ${CMAKE_BINARY_DIR}/generated)
