ftwire_add_library(dds
  SOURCES src/qos.cpp src/participant.cpp src/time.cpp src/convert.cpp src/process_stats.cpp src/health.cpp
  DEPS ftwire::msgs ftwire::geometry fastrtps Threads::Threads)
target_include_directories(ftwire_dds PRIVATE ${CMAKE_BINARY_DIR}/generated)
