if(NOT TARGET ftwire-arm)
  return()
endif()
ftwire_add_gtest(arm_service_test SOURCES arm_service_test.cpp
  DEPS ftwire::control ftwire::dds ftwire_test_support LABELS integration TIMEOUT 180)
add_dependencies(arm_service_test ftwire-arm)
if(TARGET ftwire)
  add_dependencies(arm_service_test ftwire)  # the CLI test (skipped when the CLI is not built)
endif()
