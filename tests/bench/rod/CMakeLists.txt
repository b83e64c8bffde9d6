ftwire_add_benchmark(bench_rod SOURCES bench_rod.cpp DEPS ftwire::rod)
