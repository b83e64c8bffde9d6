if(NOT TARGET ftwire-shape)
  return()
endif()
ftwire_add_gtest(shape_service_test SOURCES shape_service_test.cpp
  DEPS ftwire::dds ftwire::estimation ftwire::control ftwire::rod ftwire_test_support LABELS integration TIMEOUT 120)
target_include_directories(shape_service_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sensing)
add_dependencies(shape_service_test ftwire-shape)
