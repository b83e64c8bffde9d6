ftwire_add_gtest(test_sensing
  SOURCES test_processing.cpp test_pipeline.cpp test_calibration.cpp test_detectors.cpp
  DEPS ftwire::sensing LABELS unit TIMEOUT 60)
ftwire_add_gtest(test_sensing_netft
  SOURCES test_netft.cpp
  DEPS ftwire::sensing Threads::Threads LABELS unit TIMEOUT 60)
