# End-to-end latency of the perception chain over DDS on loopback: raw wrench published →
# ftwire-sensing → ftwire-shape → WireShape received. A plain executable (custom main).
if(NOT TARGET ftwire-sensing OR NOT TARGET ftwire-shape)
  return()
endif()
ftwire_add_benchmark(bench_latency SOURCES bench_latency.cpp DEPS ftwire::dds ftwire_test_support)
if(TARGET bench_latency)
  target_include_directories(bench_latency PRIVATE ${CMAKE_SOURCE_DIR}/tests/integration/sensing)
  add_dependencies(bench_latency ftwire-sensing ftwire-shape)
endif()
