ftwire_add_benchmark(bench_rod SOURCES bench_rod.cpp DEPS ftwire::rod)
ftwire_add_benchmark(bench_rod_count SOURCES count_rod.cpp DEPS ftwire::rod)
