ftwire_add_gtest(geometry_se3_test SOURCES se3_test.cpp DEPS ftwire::geometry LABELS unit TIMEOUT 60)
ftwire_add_gtest(geometry_polyline_test SOURCES polyline_test.cpp DEPS ftwire::geometry LABELS unit TIMEOUT 60)
