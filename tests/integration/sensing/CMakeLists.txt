if(NOT TARGET ftwire-sensing)
  return()
endif()
ftwire_add_gtest(sensing_service_test SOURCES sensing_service_test.cpp
  DEPS ftwire::dds ftwire::estimation ftwire_test_support LABELS integration TIMEOUT 120)
target_include_directories(sensing_service_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(sensing_service_test ftwire-sensing)
