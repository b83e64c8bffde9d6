ftwire_add_gtest(sim_service_test SOURCES sim_service_test.cpp
  DEPS ftwire::dds ftwire_test_support LABELS integration TIMEOUT 240)
add_dependencies(sim_service_test ftwire-sim)
