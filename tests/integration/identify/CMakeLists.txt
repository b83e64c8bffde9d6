if(NOT TARGET ftwire-identify)
  return()
endif()
ftwire_add_gtest(identify_service_test SOURCES identify_service_test.cpp
  DEPS ftwire::dds ftwire::identification ftwire::rod ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 150)
target_include_directories(identify_service_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
add_dependencies(identify_service_test ftwire-identify ftwire)
if(TARGET ftwire-sim AND TARGET ftwire-sensing)
  # sim → sensing → identify over real DDS (three services + the CLI as child processes).
  ftwire_add_gtest(identify_chain_test SOURCES identify_chain_test.cpp
    DEPS ftwire::dds ftwire_test_support
    LABELS integration TIMEOUT 150)
  target_include_directories(identify_chain_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
  add_dependencies(identify_chain_test ftwire-sim ftwire-sensing ftwire-identify ftwire)
  set_tests_properties(identify_chain_test PROPERTIES RUN_SERIAL ON)
endif()
