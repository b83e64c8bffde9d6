if(TARGET ftwire_identification)
  ftwire_add_benchmark(bench_identification
    SOURCES bench_identification.cpp
    DEPS ftwire::identification)
  if(TARGET bench_identification)
    target_include_directories(bench_identification PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../unit/identification)
  endif()
  # Not a test and not a benchmark: prints the README tables (cost comparison, error against
  # number of samples per preset). Run: identification_study [table|compare|probe|sim|sim-ideal] [repeats].
  ftwire_add_executable(identification_study SOURCES identification_study.cpp
    DEPS ftwire::identification ftwire::sim ftwire::sensing)
  target_include_directories(identification_study PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../unit/identification)
  set_target_properties(identification_study PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
