if(NOT TARGET ftwire_control)
  return()
endif()
ftwire_add_benchmark(bench_control SOURCES bench_control.cpp DEPS ftwire::control ftwire::sim)
