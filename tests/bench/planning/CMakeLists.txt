if(TARGET ftwire_rod)
  ftwire_add_benchmark(bench_planning SOURCES bench_planning.cpp DEPS ftwire::planning)
endif()
