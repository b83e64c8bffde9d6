if(NOT TARGET ftwire_view)
  return()
endif()
ftwire_add_gtest(test_view
  SOURCES test_foxglove_protocol.cpp test_scene_json.cpp
  DEPS ftwire::view
  LABELS unit view
  TIMEOUT 60)
target_include_directories(test_view PRIVATE ${CMAKE_BINARY_DIR}/generated)
