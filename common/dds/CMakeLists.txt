ftwire_add_library(dds
  SOURCES src/qos.cpp src/participant.cpp src/security.cpp src/time.cpp src/convert.cpp src/process_stats.cpp src/health.cpp src/handshake_watch.cpp
  DEPS ftwire::msgs ftwire::geometry fastrtps Threads::Threads
  PRIVATE_DEPS tinyxml2::tinyxml2)  # Fast DDS's own XML parser (a dependency of libfastrtps-dev)
target_include_directories(ftwire_dds PRIVATE ${CMAKE_BINARY_DIR}/generated)
