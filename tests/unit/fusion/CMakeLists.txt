if(NOT TARGET ftwire_estimation)
  return()
endif()
ftwire_add_gtest(estimation_fusion_test SOURCES fusion_test.cpp DEPS ftwire::estimation LABELS unit TIMEOUT 120)
