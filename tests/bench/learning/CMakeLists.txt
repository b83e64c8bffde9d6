if(NOT TARGET ftwire_learning)
  return()
endif()
ftwire_add_benchmark(bench_learning SOURCES bench_learning.cpp DEPS ftwire::learning ftwire::estimation ftwire::rod)
