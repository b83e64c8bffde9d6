ftwire_add_benchmark(bench_sensing SOURCES bench_sensing.cpp DEPS ftwire::sensing)
