ftwire_add_benchmark(bench_control SOURCES bench_control.cpp DEPS ftwire::control)
