# `ftwire view` over real DDS, read by clients ftwire did not write: the Foxglove client from npm
# (@foxglove/ws-protocol), Foxglove's JSON Schemas (@foxglove/schemas + ajv), and the web page
# in headless Chromium (puppeteer-core driving Debian's chromium). The npm packages are fetched
# at build time into build/…/npm/view-tests; without them (or without chromium) the tests skip
# and say why.
if(NOT TARGET ftwire OR NOT TARGET ftwire_view)
  return()
endif()
set(_npm ${CMAKE_BINARY_DIR}/npm/view-tests)
ftwire_npm_packages(_stamp PACKAGE_JSON ${CMAKE_CURRENT_SOURCE_DIR}/package.json NPM_DIR ${_npm}
  COMMENT "Foxglove client, schemas and puppeteer-core for the view tests")
add_custom_target(view_test_npm ALL DEPENDS ${_stamp})
ftwire_add_gtest(view_test SOURCES view_test.cpp
  DEPS ftwire::view ftwire::dds ftwire_test_support nlohmann_json::nlohmann_json LABELS integration TIMEOUT 240)
# The page test renders in software (SwiftShader): alone, so its frame rate measures the page.
set_tests_properties(view_test PROPERTIES RUN_SERIAL TRUE)
ftwire_sanitizer_regex_warning(view_test)
target_compile_definitions(view_test PRIVATE FTWIRE_VIEW_TEST_NPM_DIR="${_npm}" FTWIRE_VIEW_WEB_DIR="${FTWIRE_WEB_DIR}"
                                             FTWIRE_VIEW_TEST_OUT_DIR="${CMAKE_BINARY_DIR}/view")
add_dependencies(view_test ftwire view_test_npm)
