if(NOT TARGET ftwire-sim OR NOT TARGET ftwire-sensing OR NOT TARGET ftwire-shape OR NOT TARGET ftwire_dataset)
  return()
endif()
# `ftwire record` over real DDS between real processes: ftwire-sim → ftwire-sensing → ftwire-shape,
# the recorder and this test's own subscribers (and the sim's truth); a dead ftwire-sensing, SIGINT,
# `ftwire estimate` on the file, torn rows.
ftwire_add_gtest(record_test SOURCES record_test.cpp
  DEPS ftwire::dds ftwire::sensing ftwire::dataset ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 120)
target_include_directories(record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
add_dependencies(record_test ftwire-sim ftwire-sensing ftwire-shape ftwire)
set_tests_properties(record_test PROPERTIES RUN_SERIAL ON)
