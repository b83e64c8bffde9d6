if(NOT TARGET ftwire_sim_dataset)
  return()
endif()
ftwire_add_benchmark(bench_dataset SOURCES bench_dataset.cpp DEPS ftwire::sim_dataset ftwire::sensing)
