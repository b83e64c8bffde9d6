ftwire_add_gtest(geometry_se3_test SOURCES se3_test.cpp DEPS ftwire::geometry LABELS unit TIMEOUT 60)
