# `ftwire calibrate --sim` end to end (in-process simulator, no DDS): the CLI's calibration
# recovers the simulator's true sensor gain and, loaded by the sensing pipeline from its file,
# reduces the wrench error against the simulator's truth.
if(NOT TARGET ftwire OR NOT TARGET ftwire_sim_recording)
  return()
endif()
ftwire_add_gtest(e2e_calibrate SOURCES calibrate_e2e_test.cpp
  DEPS ftwire::sim_recording ftwire_test_support nlohmann_json::nlohmann_json LABELS e2e TIMEOUT 240)
add_dependencies(e2e_calibrate ftwire)
