if(NOT TARGET ftwire-identify)
  return()
endif()
ftwire_add_gtest(identify_service_test SOURCES identify_service_test.cpp
  DEPS ftwire::dds ftwire::identification ftwire::rod ftwire_test_support nlohmann_json::nlohmann_json
  LABELS integration TIMEOUT 150)
target_include_directories(identify_service_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
add_dependencies(identify_service_test ftwire-identify ftwire)
