ftwire_add_gtest(test_sensing
  SOURCES test_processing.cpp test_pipeline.cpp test_calibration.cpp test_detectors.cpp
    test_motion_alignment.cpp
  DEPS ftwire::sensing ftwire::rod LABELS unit TIMEOUT 60)
ftwire_add_gtest(test_sensing_netft
  SOURCES test_netft.cpp
  DEPS ftwire::sensing Threads::Threads LABELS unit TIMEOUT 60)
# Gravity-aware model wrench (header-only, needs common/rod; the test takes its wire from the simulator presets).
if(TARGET ftwire_sim_recording)
  ftwire_add_gtest(test_sensing_loaded_fit
    SOURCES test_loaded_model_wrench.cpp
    DEPS ftwire::sim_recording LABELS unit TIMEOUT 120)
endif()
