ftwire_add_library(geometry SOURCES src/se3.cpp src/polyline.cpp DEPS Eigen3::Eigen)
