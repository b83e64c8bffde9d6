# ftwire-plan in a separate process over real DDS, and the two-namespace multi-host launcher.
if(NOT TARGET ftwire-plan)
  return()
endif()
ftwire_add_gtest(plan_service_test SOURCES plan_service_test.cpp
  DEPS ftwire::bridge ftwire::planning ftwire::rod ftwire::collision ftwire::dds ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration planning TIMEOUT 150)
target_include_directories(plan_service_test PRIVATE ${CMAKE_SOURCE_DIR}/services/planning)
add_dependencies(plan_service_test ftwire-plan)
# goal_encoder: trains a small SnCAE in the test (with LibTorch; else checks the key is refused).
ftwire_add_gtest(plan_goal_encoder_test SOURCES plan_goal_encoder_test.cpp
  DEPS ftwire::bridge ftwire::planning ftwire::rod ftwire::collision ftwire::dds ftwire_test_support
  LABELS integration planning TIMEOUT 240)
target_include_directories(plan_goal_encoder_test PRIVATE ${CMAKE_SOURCE_DIR}/services/planning)
add_dependencies(plan_goal_encoder_test ftwire-plan)
if(TARGET ftwire_learning)
  target_link_libraries(plan_goal_encoder_test PRIVATE ftwire::learning nlohmann_json::nlohmann_json)
  target_compile_definitions(plan_goal_encoder_test PRIVATE FTWIRE_HAVE_LEARNING=1)
endif()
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
