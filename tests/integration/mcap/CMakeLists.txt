if(NOT TARGET ftwire-sim OR NOT TARGET ftwire-sensing OR NOT TARGET ftwire-shape OR NOT TARGET ftwire_mcap)
  return()
endif()
# `ftwire record --mcap` over real DDS between real processes (ftwire-sim → ftwire-sensing →
# ftwire-shape), the file read by an MCAP reader ftwire did not write (@mcap/core under node, with
# Foxglove's ros2msg parser and CDR decoder; npm packages fetched at build time into
# build/…/npm/mcap-tests, the test skips and says why without them), then `ftwire replay` into a
# fresh ftwire-shape, whose shapes must reproduce the recorded ones; bad input and SIGTERM.
set(_npm ${CMAKE_BINARY_DIR}/npm/mcap-tests)
ftwire_npm_packages(_stamp PACKAGE_JSON ${CMAKE_CURRENT_SOURCE_DIR}/package.json NPM_DIR ${_npm}
  COMMENT "@mcap/core, fzstd and Foxglove's ros2msg decoders for the MCAP tests")
add_custom_target(mcap_test_npm ALL DEPENDS ${_stamp})
ftwire_add_gtest(mcap_record_test SOURCES mcap_record_test.cpp
  DEPS ftwire::mcap ftwire::dds ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 180)
target_include_directories(mcap_record_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
target_compile_definitions(mcap_record_test PRIVATE FTWIRE_MCAP_TEST_NPM_DIR="${_npm}"
                                                    FTWIRE_MCAP_CHECK_JS="${CMAKE_CURRENT_SOURCE_DIR}/check_mcap.js")
add_dependencies(mcap_record_test ftwire-sim ftwire-sensing ftwire-shape ftwire mcap_test_npm)
set_tests_properties(mcap_record_test PROPERTIES RUN_SERIAL ON)
