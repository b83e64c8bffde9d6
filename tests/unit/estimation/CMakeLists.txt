if(NOT TARGET ftwire_estimation)
  return()
endif()
ftwire_add_gtest(test_estimation SOURCES test_estimation.cpp test_loaded_backend.cpp
  DEPS ftwire::estimation ftwire::sim Threads::Threads LABELS unit TIMEOUT 60)
