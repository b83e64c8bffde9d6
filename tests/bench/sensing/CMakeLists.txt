ftwire_add_benchmark(bench_sensing SOURCES bench_sensing.cpp DEPS ftwire::sensing)
# Studies (plain programs, run by hand; figures in common/sensing/README.md): in-process
# simulator + sensing pipeline (+ shape backend / collision detector), no DDS.
if(TARGET ftwire_sim_recording AND TARGET ftwire_estimation)
  ftwire_add_benchmark(shape_accuracy SOURCES shape_accuracy.cpp DEPS ftwire::sim_recording ftwire::estimation)
  if(TARGET ftwire_control)
    ftwire_add_benchmark(collision_study SOURCES collision_study.cpp DEPS ftwire::sim_recording ftwire::control)
  endif()
endif()
