if(NOT TARGET ftwire-sim OR NOT TARGET ftwire-sensing OR NOT TARGET ftwire-shape OR NOT TARGET ftwire_dataset)
  return()
endif()
# `ftwire record` over real DDS between real processes: ftwire-sim → ftwire-sensing → ftwire-shape,
# the recorder and this test's own subscribers; SIGINT, a dead peer, and `ftwire estimate` on the file.
ftwire_add_gtest(record_test SOURCES record_test.cpp
  DEPS ftwire::dds ftwire::sensing ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 120)
target_include_directories(record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
add_dependencies(record_test ftwire-sim ftwire-sensing ftwire-shape ftwire)
set_tests_properties(record_test PROPERTIES RUN_SERIAL ON)
