# ftwire-plan in a separate process over real DDS, and the two-namespace multi-host launcher.
if(NOT TARGET ftwire-plan)
  return()
endif()
ftwire_add_gtest(plan_service_test SOURCES plan_service_test.cpp
  DEPS ftwire::bridge ftwire::planning ftwire::rod ftwire::collision ftwire::dds ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration planning TIMEOUT 150)
target_include_directories(plan_service_test PRIVATE ${CMAKE_SOURCE_DIR}/services/planning)
add_dependencies(plan_service_test ftwire-plan)
if(TARGET ftwire)
  add_dependencies(plan_service_test ftwire)
  # deploy/launch-netns.sh: two network namespaces over a veth pair, UDP only. Needs root and
  # `ip netns`; the script exits 77 (skipped) otherwise.
  add_test(NAME plan_netns_test
    COMMAND ${CMAKE_SOURCE_DIR}/deploy/launch-netns.sh --test --bin-dir ${CMAKE_BINARY_DIR}/bin
            --scene ${CMAKE_SOURCE_DIR}/deploy/scenes/narrow_passage.yaml)
  ftwire_test_timeout(_timeout 120)
  set_tests_properties(plan_netns_test PROPERTIES TIMEOUT ${_timeout} SKIP_RETURN_CODE 77 LABELS "integration;planning")
endif()
