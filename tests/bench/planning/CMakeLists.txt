if(TARGET ftwire_rod AND TARGET ftwire_sim)
  ftwire_add_benchmark(bench_planning SOURCES bench_planning.cpp DEPS ftwire::planning ftwire::sim)
endif()
