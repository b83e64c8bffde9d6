if(NOT TARGET ftwire_mcap)
  return()
endif()
ftwire_add_benchmark(bench_mcap SOURCES bench_mcap.cpp DEPS ftwire::mcap ftwire::msgs)
